// Every example `gangue --help` and the subcommands' --help print runs on the shipped samples
// (issue 17 item 5): the lines starting with "gangue " are taken from the help text itself,
// run from the repository root with their --out moved to a temporary folder, and must exit 0.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "tests/pipelines/subprocess_util.hpp"

namespace {

namespace fs = std::filesystem;

std::string help_of(const std::string& args, const fs::path& log) {
  const std::string cmd =
      std::string("'") + GANGUE_BIN + "' " + args + " --help > '" + log.string() + "' 2>&1";
  EXPECT_EQ(std::system(cmd.c_str()), 0) << args;
  return test_subprocess::slurp(log);
}

/// The trimmed lines of `text` that start with "gangue ".
std::vector<std::string> example_lines(const std::string& text) {
  std::vector<std::string> v;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    const std::size_t b = line.find_first_not_of(' ');
    if (b != std::string::npos && line.compare(b, 7, "gangue ") == 0) v.push_back(line.substr(b));
  }
  return v;
}

TEST(HelpExamples, EveryExampleInTheHelpRunsOnTheShippedSamplesSlow) {
  const fs::path tmp = fs::temp_directory_path() / ("gangue_help_ex_" + std::to_string(::getpid()));
  fs::remove_all(tmp);
  fs::create_directories(tmp);
  const std::string top = help_of("", tmp / "help.txt");
  // The subcommands listed under "Subcommands:", each with its own help.
  std::vector<std::string> subs;
  {
    std::istringstream in(top.substr(top.find("Subcommands:")));
    std::string line;
    std::getline(in, line);
    while (std::getline(in, line) && line.rfind("  ", 0) == 0) {
      std::istringstream w(line);
      std::string name;
      w >> name;
      subs.push_back(name);
    }
  }
  ASSERT_GE(subs.size(), 8u) << top;
  std::set<std::string> lines;
  std::set<std::string> with_examples;
  for (const std::string& l : example_lines(top)) lines.insert(l);
  for (const std::string& s : subs)
    for (const std::string& l : example_lines(help_of(s, tmp / "help.txt"))) {
      lines.insert(l);
      with_examples.insert(s);
      EXPECT_EQ(l.rfind("gangue " + s + " ", 0), 0u) << s << "'s help shows: " << l;
    }
  // The top-level list is the union of the subcommands' examples.
  EXPECT_EQ(example_lines(top).size(), lines.size());
  EXPECT_GE(with_examples.size(), 6u);
  int k = 0;
  for (const std::string& l : lines) {
    std::string cmd = std::string("'") + GANGUE_BIN + "'" + l.substr(6);
    const fs::path out = tmp / ("run" + std::to_string(k++));
    cmd = std::regex_replace(cmd, std::regex("--out out/[^ ]+"), "--out '" + out.string() + "'");
    const fs::path log = tmp / "log.txt";
    const std::string full = "cd '" + std::string(GANGUE_SOURCE_DIR) + "' && OMP_NUM_THREADS=1 " +
                             cmd + " > '" + log.string() + "' 2>&1";
    EXPECT_EQ(std::system(full.c_str()), 0) << l << "\n" << test_subprocess::slurp(log);
    if (l.find("--out") != std::string::npos) {
      EXPECT_TRUE(fs::exists(out)) << l << ": its --out was not moved to the temporary folder";
    }
  }
  fs::remove_all(tmp);
}

}  // namespace
