// libFuzzer target: the `apfc model` command line. An input is the argument list, one argument
// per line, parsed by the CLI's own option set and, when it parses, run (JSON discarded). Every
// input must end in an exit status; a crash or sanitizer report is a finding.
#include <CLI/CLI.hpp>
#include <cstddef>
#include <cstdint>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "model_command.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::vector<std::string> args{"apfc"};
  std::string cur;
  for (std::size_t i = 0; i < size; ++i) {
    const char c = static_cast<char>(data[i]);
    if (c == '\n') {
      args.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  if (!cur.empty()) args.push_back(cur);
  std::vector<const char*> argv;
  for (const auto& a : args) argv.push_back(a.c_str());
  CLI::App app{"apfc"};
  apfc::cli::ModelRequest req;
  auto* model = apfc::cli::addModelCommand(app, req);
  try {
    app.parse(static_cast<int>(argv.size()), argv.data());
  } catch (const CLI::ParseError&) {
    return 0;
  }
  if (!*model) return 0;
  std::ostringstream sink;
  std::streambuf* old = std::cout.rdbuf(sink.rdbuf());
  (void)apfc::cli::modelCommand(req);
  std::cout.rdbuf(old);
  return 0;
}
