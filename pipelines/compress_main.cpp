// gangue compress CONFIG: particle factory, deposition and the confined compression test.
#include <iostream>
#include <memory>

#include "pipelines/commands.hpp"
#include "pipelines/compress_report.hpp"
#include "pipelines/compress_spec.hpp"
#include "pipelines/compression.hpp"
#include "pipelines/config.hpp"
#include "pipelines/output.hpp"

namespace pipelines {
namespace {

struct CompressArgs {
  std::string config;
  CommonOptions common;
  bool quiet = false;
};

void run_compress(const CompressArgs& a) {
  apply_threads(a.common.threads);
  // Read and check everything before anything is written.
  const Config cfg = Config::load(a.config, a.common.set);
  const CompressSpec spec = read_compress_spec(cfg);
  prepare_output_dir(a.common.out, a.common.force);
  write_file_atomic(a.common.out / "config.resolved.toml", cfg.resolved_toml());
  const bool quiet = a.quiet;
  const CompressionRun run = run_compression(spec, a.common.seed, [quiet](const std::string& s) {
    if (!quiet) std::cerr << "gangue compress: " << s << "\n";
  });
  const CompressReport report = write_compress_results(spec, run, a.config, a.common.out);
  if (!a.quiet) std::cout << report.text;
  if (!run.target_reached) std::cerr << "gangue compress: warning: " << run.stop_reason << "\n";
}

}  // namespace

void register_compress_command(CLI::App& app) {
  auto args = std::make_shared<CompressArgs>();
  CLI::App* cmd = app.add_subcommand(
      "compress", "graded gangue in the steel drum, deposited and compressed by the platen");
  cmd->add_option("config", args->config, "test configuration (TOML, docs/compress.md)")
      ->required()
      ->check(CLI::ExistingFile);
  add_common_options(*cmd, args->common, "out/compress");
  cmd->add_flag("-q,--quiet", args->quiet, "no progress output");
  cmd->callback([args] { run_compress(*args); });
}

}  // namespace pipelines
