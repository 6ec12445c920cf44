// The `idcal` executable: a thin shell over idcal::cli::Main.
#include <iostream>
#include <string>
#include <vector>

#include "idcal/cli/commands.h"

int main(int argc, char** argv) {
  const std::vector<std::string> args(argv + 1, argv + argc);
  return idcal::cli::Main(args, std::cout, std::cerr);
}
