// tebench: the command line. The only translation unit that includes CLI11 (it is slow to
// compile); each subcommand's work lives in its own file.
#include "harness/cli.h"

#include <CLI/CLI.hpp>
#include <exception>
#include <iostream>
#include <nlohmann/json.hpp>

#include "harness/compare.h"
#include "harness/merge.h"
#include "harness/metrics_table.h"
#include "harness/reference.h"
#include "harness/report.h"
#include "harness/runner.h"
#include "harness/solve_command.h"
#include "harness/sweep.h"
#include "harness/track_command.h"
#include "harness/work_precision.h"
#include "problems/input_error.h"

namespace tebench {

int tebenchMain(int argc, char** argv) {
  CLI::App app{"tebench: time-energy optimal motion along specified paths, every method family"};
  app.require_subcommand(1);
  app.set_version_flag("--version", [] { return tebench::versionString(); }, "print the version and git commit");

  app.add_subcommand("list", "list the catalogue problems and the methods with their options");

  auto* check = app.add_subcommand("check", "validate a problem file or catalogue entry");
  std::string check_file;
  check->add_option("FILE", check_file, "problem file (JSON) or catalogue name")->required();

  auto* solve = app.add_subcommand("solve", "solve one problem with one method for some eps^2");
  tebench::SolveRequest req;
  std::vector<std::string> opts;
  solve->add_option("--problem", req.problem, "catalogue name or problem file")->required();
  solve->add_option("--method", req.method, "method name (see `tebench list`), a comma-separated list, or all")
      ->required();
  solve->add_option("--eps2", req.eps2, "eps^2 values, comma-separated (default: the problem's list)")->delimiter(',');
  solve->add_option("--option,-o", opts, "method option NAME=VALUE (repeatable)");
  solve->add_option("--eval-intervals", req.eval_intervals, "evaluator grid size")->check(CLI::Range(2, 10000000));
  solve
      ->add_option("--feasibility-tolerance", req.feasibility_tolerance,
                   "largest torque / joint velocity violation, relative to |limit|, of a feasible case")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  auto* json_flag = solve->add_flag("--json", req.json, "one JSON object per line per (method, eps^2)");
  solve
      ->add_option("--profile-points", req.profile_points,
                   "with --json: add the profile (s, s', t, tau) and detail series, decimated to N intervals")
      ->check(CLI::Range(0, 100000))
      ->needs(json_flag);
  solve->add_option("--track", req.track,
                    "also simulate this controller (pd, pd-ct, pd-ff) tracking every solved, feasible case");
  auto* traj = solve->add_option("--trajectory", req.trajectory,
                                 "write each solved case's uniform-time trajectory to FILE.csv or FILE.json");
  solve->add_option("--rate", req.trajectory_rate, "with --trajectory: samples per second [Hz]")
      ->check(CLI::PositiveNumber)
      ->needs(traj)
      ->capture_default_str();

  auto* run = app.add_subcommand("run", "run a sweep file in worker processes; results under OUTPUT/<name>/");
  std::string sweep_file;
  tebench::RunOptions run_opt;
  run->add_option("SWEEP", sweep_file, "sweep file (JSON, docs/sweep-format.md)")->required();
  run->add_option("--output", run_opt.output_root, "folder holding the run folders")->capture_default_str();
  run->add_option("--jobs,-j", run_opt.jobs, "worker processes at once (default: number of cores)")
      ->check(CLI::Range(1, 256));
  run->add_flag("--force", run_opt.force, "re-run every case, even those done with the same inputs");
  run->add_flag("--retry-failed", run_opt.retry_failed, "re-run the cases recorded crashed or timeout");
  run->add_flag("--drop-other-cases", run_opt.drop_other_cases,
                "discard the folder's records of cases that are not in this sweep (else refused)");
  bool no_figures = false;
  run->add_flag("--no-figures", no_figures, "skip figures and report.md");
  run->add_option("--shard", run_opt.shard, "run only shard K of N (K/N) into OUTPUT/<name>.shard-K-of-N/");

  auto* merge = app.add_subcommand("merge", "merge the shard folders of a sweep into OUTPUT/<name>/");
  std::vector<std::string> merge_runs;
  tebench::MergeOptions merge_opt;
  merge->add_option("RUN", merge_runs, "shard folders (tebench run --shard K/N)")->required();
  merge->add_option("--output", merge_opt.output_root, "folder holding the run folders")->capture_default_str();
  merge->add_flag("--no-figures", no_figures, "skip figures and report.md");

  auto* report = app.add_subcommand("report", "re-make figures/ and report.md of a run folder");
  std::string report_dir;
  report->add_option("RUN_DIR", report_dir, "run folder, e.g. results/default")->required();
  std::string report_baseline;
  bool report_no_baseline = false;
  auto* baseline_opt = report->add_option(
      "--baseline", report_baseline,
      "earlier run folder: its time-to-accuracy table is kept in RUN_DIR/baseline.json and the report shows this "
      "run's times against it");
  report->add_flag("--no-baseline", report_no_baseline, "remove RUN_DIR/baseline.json")->excludes(baseline_opt);

  auto* reference = app.add_subcommand(
      "reference", "compute the stored references (T, J with error bars) of a problem, docs/references.md");
  std::string ref_problem, ref_output;
  std::vector<std::string> ref_eps2;
  tebench::ReferenceOptions ref_opt;
  reference->add_option("PROBLEM", ref_problem, "catalogue name or problem file")->required();
  reference->add_option("--output", ref_output, "file to write (default: <problem>.reference.json beside the problem)");
  reference->add_option("--eps2", ref_eps2, "eps^2 values, comma-separated (default: the problem's list)")
      ->delimiter(',');
  reference->add_option("--tight-rtol", ref_opt.tight_rtol, "bangbang/pmp tolerance of the reference")
      ->capture_default_str()
      ->check(CLI::Range(1e-14, 1e-2));
  reference->add_option("--check-rtol", ref_opt.check_rtol, "bangbang/pmp tolerance of the refinement check")
      ->capture_default_str()
      ->check(CLI::Range(1e-14, 1e-2));
  reference->add_option("--ipopt-grids", ref_opt.ipopt_grids, "ipopt grid sequence, each twice the previous")
      ->delimiter(',')
      ->check(CLI::Range(2, 1000000));
  reference->add_option("--eval-intervals", ref_opt.eval_intervals, "evaluator grid size")
      ->capture_default_str()
      ->check(CLI::Range(2, 10000000));
  reference->add_flag("--update", ref_opt.update,
                      "replace only the computed eps2 in the existing file (made for the same problem file), "
                      "appending this command to its record");

  auto* compare = app.add_subcommand("compare", "compare two runs case by case; exit 1 on a regression");
  std::string run_a, run_b;
  tebench::CompareOptions cmp;
  compare->add_option("RUN_A", run_a, "reference run folder (or results.json)")->required();
  compare->add_option("RUN_B", run_b, "new run folder (or results.json)")->required();
  // One tolerance option per compared column of the result table (harness/metrics_table.cpp).
  for (const tebench::ResultColumn& c : tebench::resultColumns()) {
    if (c.compare.kind == tebench::CompareRule::Kind::kNone || c.compare.kind == tebench::CompareRule::Kind::kFlag)
      continue;
    cmp.tolerance[c.name] = c.compare.tolerance;
    compare
        ->add_option(c.compare.option, cmp.tolerance[c.name],
                     std::string(c.compare.kind == tebench::CompareRule::Kind::kRelative ? "relative " : "absolute ") +
                         c.name + " tolerance")
        ->capture_default_str();
  }
  compare->add_flag("--strict", cmp.strict, "fail on any change beyond tolerance, improvements too");
  compare->add_flag("--allow-missing-methods", cmp.allow_missing_methods,
                    "skip cases of methods RUN_B does not have at all");
  compare->add_flag("--verbose,-v", cmp.verbose, "list every case that changed, not only the summary");

  auto* track = app.add_subcommand("track", "solve one case and simulate a controller tracking it (docs/tracking.md)");
  tebench::TrackRequest trq;
  std::vector<std::string> track_opts;
  track->add_option("--problem", trq.problem, "catalogue name or problem file")->required();
  track->add_option("--method", trq.method, "method name (see `tebench list`)")->required();
  track->add_option("--eps2", trq.eps2, "eps^2")->required();
  track->add_option("--option,-o", track_opts, "method option NAME=VALUE (repeatable)");
  track->add_option("--controller", trq.controller, "pd, pd-ct (computed torque) or pd-ff (reference torque)")
      ->capture_default_str();
  track->add_option("--rate", trq.tracking.rate_hz, "control rate [Hz] (0: continuous)")
      ->check(CLI::Range(0.0, 1e7))
      ->capture_default_str();
  track->add_option("--omega", trq.tracking.natural_frequency, "gains rule: natural frequency [rad/s]")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  track->add_option("--zeta", trq.tracking.damping, "gains rule: damping ratio")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  track->add_option("--mass-scale", trq.tracking.mass_scale, "plant masses and inertias x this (model error)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  track->add_option("--tail", trq.tracking.tail_s, "time simulated after the motion [s]")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  track->add_flag("--motors", trq.motors, "drive every joint through the default DC motor");
  bool track_no_sat = false;
  track->add_flag("--no-saturation", track_no_sat, "do not clamp the commanded torque at the limits");
  track->add_option("--csv", trq.csv, "write the simulated trajectory (CSV) to this file");

  // Every argument ends up in JSON (provenance, records), which holds UTF-8 only.
  for (int i = 1; i < argc; ++i) {
    try {
      (void)nlohmann::json(std::string(argv[i])).dump();
    } catch (const nlohmann::json::exception&) {
      std::cerr << "tebench: error: argument " << i << " ('"
                << nlohmann::json(std::string(argv[i])).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace)
                << "') is not valid UTF-8 (file names and values are written to JSON files, which are UTF-8)\n";
      return 2;
    }
  }
  // A command-line mistake is bad input like any other: CLI11's message, exit code 2 (help: 0).
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }

  try {
    if (app.got_subcommand("list")) return tebench::runList(std::cout);
    if (app.got_subcommand("check")) return tebench::runCheck(check_file, std::cout);
    if (app.got_subcommand("solve")) {
      for (const auto& o : opts) {
        for (const auto& [k, v] : tebench::parseOptionList(o))
          if (!req.options.emplace(k, v).second)
            throw tebench::InputError("option " + k + " is given twice (" + k + "=" + req.options[k] + " and " + k +
                                      "=" + v + ")");
      }
      return tebench::runSolve(req, std::cout);
    }
    if (app.got_subcommand("run")) {
      const tebench::Sweep sweep = tebench::loadSweep(sweep_file);
      for (int i = 0; i < argc; ++i) run_opt.command_line += (i ? " " : "") + std::string(argv[i]);
      run_opt.figures = !no_figures;
      run_opt.sweep_file = sweep_file;
      return tebench::runSweep(sweep, run_opt, std::cout);
    }
    if (app.got_subcommand("merge")) {
      for (int i = 0; i < argc; ++i) merge_opt.command_line += (i ? " " : "") + std::string(argv[i]);
      merge_opt.figures = !no_figures;
      return tebench::runMerge(merge_runs, merge_opt, std::cout);
    }
    if (app.got_subcommand("report")) {
      if (!report_baseline.empty()) tebench::writeBaseline(report_dir, report_baseline);
      if (report_no_baseline && tebench::removeBaseline(report_dir))
        std::cout << "tebench: removed " << report_dir << "/baseline.json\n";
      const std::string note = tebench::writeFiguresAndReport(report_dir, std::cout);
      if (!note.empty()) std::cout << note << "\n";
      return 0;
    }
    if (app.got_subcommand("reference")) {
      if (!ref_eps2.empty()) ref_opt.eps2 = tebench::parseEps2List(ref_eps2, "--eps2");
      for (size_t k = 1; k < ref_opt.ipopt_grids.size(); ++k)
        if (ref_opt.ipopt_grids[k] != 2 * ref_opt.ipopt_grids[k - 1])
          throw tebench::InputError("--ipopt-grids: each grid must be twice the previous (Richardson at ratio 2)");
      return tebench::runReference(ref_problem, ref_output, ref_opt, std::cout);
    }
    if (app.got_subcommand("compare")) return tebench::runCompare(run_a, run_b, cmp, std::cout);
    if (app.got_subcommand("track")) {
      for (const auto& o : track_opts) {
        const auto m = tebench::parseOptionList(o);
        trq.options.insert(m.begin(), m.end());
      }
      trq.tracking.saturate = !track_no_sat;
      return tebench::runTrack(trq, std::cout);
    }
  } catch (const tebench::InputError& e) {
    std::cerr << "tebench: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "tebench: internal error: " << e.what() << "\n";
    return 4;
  }
  return 0;
}

}  // namespace tebench
