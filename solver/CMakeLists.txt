# Ipopt has no CMake config; pkg-config's imported target puts its headers
# under -isystem, so its unused parameters do not trip -Wextra -Werror.
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
# CBC (with Clp through Osi) for the MILP backend, the same way.
pkg_check_modules(CBC REQUIRED IMPORTED_TARGET cbc osi-clp)

coba_module(solver
  SOURCES src/repair.cpp src/clearing.cpp src/branch_and_bound.cpp src/certificate.cpp src/milp.cpp
  DEPS coba::model coba::temporal
  PRIVATE_DEPS PkgConfig::IPOPT PkgConfig::CBC fmt::fmt)
