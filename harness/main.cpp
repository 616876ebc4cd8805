// tebench: the command line. The only translation unit that includes CLI11 (it is slow to
// compile); each subcommand's work lives in its own file.
#include <CLI/CLI.hpp>
#include <exception>
#include <iostream>

#include "harness/solve_command.h"
#include "problems/input_error.h"

int main(int argc, char** argv) {
  CLI::App app{"tebench: time-energy optimal motion along specified paths, every method family"};
  app.require_subcommand(1);

  app.add_subcommand("list", "list the catalogue problems and the methods with their options");

  auto* check = app.add_subcommand("check", "validate a problem file");
  std::string check_file;
  check->add_option("FILE", check_file, "problem file (JSON)")->required();

  auto* solve = app.add_subcommand("solve", "solve one problem with one method for some eps^2");
  tebench::SolveRequest req;
  std::vector<std::string> opts;
  solve->add_option("--problem", req.problem, "catalogue name or problem file")->required();
  solve->add_option("--method", req.method, "method name (see `tebench list`)")->required();
  solve->add_option("--eps2", req.eps2, "eps^2 values, comma-separated (default: the problem's list)")
      ->delimiter(',');
  solve->add_option("--option,-o", opts, "method option NAME=VALUE (repeatable)");
  solve->add_option("--eval-intervals", req.eval_intervals, "evaluator grid size")->check(CLI::Range(2, 10000000));
  solve->add_flag("--json", req.json, "one JSON object per line per (method, eps^2)");

  CLI11_PARSE(app, argc, argv);

  try {
    if (app.got_subcommand("list")) return tebench::runList(std::cout);
    if (app.got_subcommand("check")) return tebench::runCheck(check_file, std::cout);
    if (app.got_subcommand("solve")) {
      for (const auto& o : opts) {
        const auto m = tebench::parseOptionList(o);
        req.options.insert(m.begin(), m.end());
      }
      return tebench::runSolve(req, std::cout);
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
