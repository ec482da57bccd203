// The command-line tools' common frame: every error is one line "<tool>: <message>" on stderr and exit status 2.
#pragma once

#include <exception>
#include <iostream>
#include <stdexcept>
#include <string>

namespace lagrangian_sim
{
/// run(), or exit status 2 with the message of whatever it throws (a bad input, an unknown system, no convergence).
template <class F>
int toolMain(const char* tool, F&& run)
{
  try
  {
    return run();
  }
  catch (const std::exception& e)
  {
    std::cerr << tool << ": " << e.what() << "\n";
    return 2;
  }
}

/// The value after the flag argv[i], advancing i; std::invalid_argument "<flag> needs a value" at the end.
inline std::string flagValue(int argc, char** argv, int& i)
{
  if (i + 1 >= argc)
    throw std::invalid_argument(std::string(argv[i]) + " needs a value");
  return argv[++i];
}

}  // namespace lagrangian_sim
