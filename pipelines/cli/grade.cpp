// gangue grade: the Talbol grading table (passing and class percentages) for one n.
#include <iostream>
#include <memory>

#include "pipelines/cli/commands.hpp"
#include "pipelines/common/config.hpp"
#include "pipelines/compress/grading.hpp"
#include "pipelines/common/output.hpp"

namespace pipelines {
namespace {

struct GradeArgs {
  double n = 0.4;
  std::string d_max = "40";
  std::string sieves = "10,20,30,40";
  CommonOptions common;
};

/// A size given in mm unless it carries a unit ("40", "40 mm", "4 cm").
double size_arg(const std::string& text, const std::string& what) {
  const std::string t =
      text.find_first_not_of("0123456789.eE+- ") == std::string::npos ? text + " mm" : text;
  return parse_quantity(t, Unit::kLength, what);
}

void run_grade(const GradeArgs& a) {
  Grading g;
  g.n = a.n;
  g.d_max = size_arg(a.d_max, "--dmax");
  std::size_t start = 0;
  while (start <= a.sieves.size()) {
    const std::size_t comma = a.sieves.find(',', start);
    const std::string item =
        a.sieves.substr(start, comma == std::string::npos ? comma : comma - start);
    g.sieves.push_back(size_arg(item, "--sieves '" + a.sieves + "'"));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  try {
    validate(g);  // before anything is written
  } catch (const std::invalid_argument& e) {
    const bool n_bad = !(g.n > 0 && g.n <= 1);
    throw std::invalid_argument(
        (n_bad ? "--n " + std::to_string(a.n) : "--sieves '" + a.sieves + "' --dmax " + a.d_max) +
        ": " + e.what());
  }
  prepare_output_dir(a.common.out, a.common.force);
  write_file_atomic(a.common.out / "grading.json", grading_json(g));
  std::cout << grading_table_text(g);
}

}  // namespace

void register_grade_command(CLI::App& app) {
  auto args = std::make_shared<GradeArgs>();
  CLI::App* cmd = app.add_subcommand("grade", "Talbol grading: passing and class percentages");
  cmd->add_option("--n", args->n, "Talbol exponent n in (0, 1]")->capture_default_str();
  cmd->add_option("--dmax", args->d_max, "largest size D [mm, or with a unit]")
      ->capture_default_str();
  cmd->add_option("--sieves", args->sieves, "sieve apertures, ascending [mm]")
      ->capture_default_str();
  add_common_options(*cmd, args->common, "out/grade");
  cmd->callback([args] { run_grade(*args); });
}

}  // namespace pipelines
