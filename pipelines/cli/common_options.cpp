#include "pipelines/cli/common_options.hpp"

#ifdef _OPENMP
#include <omp.h>
#endif

namespace pipelines {

void add_common_options(CLI::App& cmd, CommonOptions& o, const std::string& default_out,
                        const std::string& set_example) {
  o.out = default_out;
  cmd.add_option("-o,--out", o.out, "results folder")->capture_default_str();
  cmd.add_flag("--force", o.force, "replace the files of an existing results folder");
  // An unsigned option would take "-3" as 2^64 - 3: refused, naming the option.
  cmd.add_option("--seed", o.seed, "random seed")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  cmd.add_option("--set", o.set,
                 "override a config key KEY=VALUE (a TOML value; docs/config.md)" +
                     (set_example.empty() ? std::string() : ", e.g. --set " + set_example))
      ->take_all();
  cmd.add_option("--threads", o.threads, "OpenMP threads (0 = all cores)")
      ->capture_default_str()
      ->check(CLI::Range(0, 4096));
}

void apply_threads(int threads) {
#ifdef _OPENMP
  if (threads > 0) omp_set_num_threads(threads);
#else
  (void)threads;
#endif
}

}  // namespace pipelines
