// The command-line tools' common frame: every error is one line "<tool>: <message>" on stderr and exit status 2.
#pragma once

#include <algorithm>
#include <exception>
#include <iostream>
#include <stdexcept>
#include <string>
#include <vector>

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

/// `--urdf PATH`, anywhere among the arguments, made the SYSTEM argument (argv[1]) that it is: a robot's URDF is a
/// system file to every tool that takes one (a path ending in .urdf may also be given as SYSTEM itself). The other
/// arguments keep their order; argc shrinks by one.
inline void urdfAsSystem(int& argc, char** argv)
{
  for (int i = 1; i + 1 < argc; ++i)
    if (std::string(argv[i]) == "--urdf")
    {
      std::vector<char*> args{argv[0], argv[i + 1]};
      for (int k = 1; k < argc; ++k)
        if (k != i && k != i + 1)
          args.push_back(argv[k]);
      std::copy(args.begin(), args.end(), argv);
      argc = static_cast<int>(args.size());
      argv[argc] = nullptr;
      return;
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
