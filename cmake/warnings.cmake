# SPDX-License-Identifier: GPL-3.0-or-later
# Target-scoped warning flags (never global).
function(ballmesh_set_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wno-unused-parameter)
endfunction()
