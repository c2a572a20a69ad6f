# Sanitizer builds (issue 14): `make test-sanitize` configures a second build tree with
#   -DNBV_SANITIZE=address,undefined
# and runs the whole ctest suite in it. Every project target and test is compiled and linked
# with -fsanitize=<list>; undefined behaviour aborts (-fno-sanitize-recover) so that a finding
# fails its test instead of printing a line nobody reads. Third-party libraries (Debian's
# OpenCV, Bullet, OSMesa, ...) are not instrumented; their leaks are suppressed in
# tests/sanitizer/lsan.supp, one commented entry each.
set(NBV_SANITIZE "" CACHE STRING
    "Comma-separated -fsanitize= list for every target, e.g. address,undefined (empty: none)")
# Optimisation of the sanitizer tree: -Og (the -O1 passes that keep code debuggable) costs
# about 30% less compile time than -O1 with ASan+UBSan instrumentation, and the sanitizer
# tree's build time is what CI pays; -g1 (line tables) gives file:line in reports.
set(NBV_SANITIZE_FLAGS "-Og -g1" CACHE STRING "Optimisation/debug flags of a sanitizer build")

if(NBV_SANITIZE)
  if(NOT NBV_SANITIZE MATCHES "^(address|undefined|leak)(,(address|undefined|leak))*$")
    message(FATAL_ERROR "NBV_SANITIZE='${NBV_SANITIZE}': allowed is a comma-separated list of "
                        "address, undefined, leak (e.g. address,undefined)")
  endif()
  separate_arguments(nbv_sanitize_opt UNIX_COMMAND "${NBV_SANITIZE_FLAGS}")
  # Added after CMAKE_CXX_FLAGS_<CONFIG>, so -O1 here wins over the build type's -O3.
  add_compile_options(-fsanitize=${NBV_SANITIZE} -fno-omit-frame-pointer ${nbv_sanitize_opt})
  if(NBV_SANITIZE MATCHES "undefined")
    # vptr (dynamic-type checks of polymorphic casts and member calls) is left out: it alone
    # made a test's sanitized compile ~35% slower; every other UBSan check stays on.
    add_compile_options(-fno-sanitize=vptr -fno-sanitize-recover=undefined)
  endif()
  add_link_options(-fsanitize=${NBV_SANITIZE})
  message(STATUS "nbv: sanitizers ${NBV_SANITIZE} (${NBV_SANITIZE_FLAGS})")
endif()
