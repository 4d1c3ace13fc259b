// isocloud repl: explore a surface, one command at a time.
#include <csignal>
#include <iostream>

#include "commands.h"
#include "isocloud/parser/source.h"
#include "line_reader.h"
#include "repl_session.h"

namespace isocloud::cli {

namespace {

void run_repl() {
  LineReader reader;
  ReplSession session(std::cout);
  // At the prompt Ctrl-C does nothing; during a subdivision it stops it
  // (Interruption), and the session goes on.
  std::signal(SIGINT, SIG_IGN);
  if (reader.interactive()) std::cout << "isocloud repl: 'help' lists the commands, 'quit' ends.\n";
  while (const auto line = reader.read("isocloud> ")) {
    try {
      if (!session.execute(*line)) break;
    } catch (const parser::FormulaError& e) {
      std::cout << e.what() << "\n";
    } catch (const std::exception& e) {
      std::cout << "error: " << e.what() << "\n";
    }
    std::cout.flush();
  }
  std::signal(SIGINT, SIG_DFL);
}

}  // namespace

void add_repl_command(CLI::App& app) {
  app.add_subcommand("repl", "Explore surfaces interactively (or run commands from a pipe)")->callback(run_repl);
}

}  // namespace isocloud::cli
