#include "pipelines/cli/common_options.hpp"

#ifdef _OPENMP
#include <omp.h>
#endif

namespace pipelines {

void add_common_options(CLI::App& cmd, CommonOptions& o, const std::string& default_out) {
  o.out = default_out;
  cmd.add_option("-o,--out", o.out, "results folder")->capture_default_str();
  cmd.add_flag("--force", o.force, "replace the files of an existing results folder");
  cmd.add_option("--seed", o.seed, "random seed")->capture_default_str();
  cmd.add_option("--set", o.set, "override a config key: --set walls.platen.velocity=0.05")
      ->take_all();
  cmd.add_option("--threads", o.threads, "OpenMP threads (0 = all cores)")->capture_default_str();
}

void apply_threads(int threads) {
#ifdef _OPENMP
  if (threads > 0) omp_set_num_threads(threads);
#else
  (void)threads;
#endif
}

}  // namespace pipelines
