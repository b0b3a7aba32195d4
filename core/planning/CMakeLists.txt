# core/planning: trajectory optimization with Ipopt: path constraints, the NLP, the planner
# (initial guesses, row selection, restarts) and the condensed KKT solver.
add_library(stylecost_planning constraints.cc ipopt_clock.cc optimizer.cc path_check.cc
                               planner_options.cc)
target_link_libraries(stylecost_planning PUBLIC stylecost_collision PRIVATE PkgConfig::IPOPT)
# ipopt_clock.cc replaces libipopt's getrusage timers (see there): nothing calls it by name, so
# the linker is told to take it from the archive.
target_link_options(stylecost_planning INTERFACE
                    "LINKER:--undefined=_ZN5Ipopt7CpuTimeEv,--undefined=_ZN5Ipopt7SysTimeEv")
# The condensed KKT solver builds on Ipopt's internal headers (third_party/ipopt, taken from
# Debian's source of Ipopt 3.11.9): only for that version; otherwise Ipopt uses MUMPS.
# STYLECOST_FORCE_MUMPS builds the MUMPS path here too (.ci/run tests both), so that an Ipopt
# upgrade can cost speed but never correctness.
option(STYLECOST_FORCE_MUMPS "Plan with Ipopt's MUMPS only (no condensed KKT solver)" OFF)
if(IPOPT_VERSION VERSION_EQUAL 3.11.9 AND NOT STYLECOST_FORCE_MUMPS)
  target_sources(stylecost_planning PRIVATE kkt_solver.cc)
  # PRIVATE (and on the two test files that ask, through the global property): the MUMPS build
  # then compiles every other file as the default build does, and ccache shares them (.ci/run).
  target_compile_definitions(stylecost_planning PRIVATE STYLECOST_CONDENSED_KKT=1)
  set_property(GLOBAL PROPERTY STYLECOST_CONDENSED_KKT ON)
  target_link_libraries(stylecost_planning PRIVATE PkgConfig::LAPACK)
elseif(STYLECOST_FORCE_MUMPS)
  message(STATUS "STYLECOST_FORCE_MUMPS: planning uses MUMPS (slower)")
else()
  message(WARNING "Ipopt ${IPOPT_VERSION} is not 3.11.9: planning uses MUMPS (slower)")
endif()
