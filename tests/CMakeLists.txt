find_package(GTest REQUIRED)
include(GoogleTest)

# Test data copied into the repository (the project builds and tests on its own).
set(RVDSIM_TEST_DATA_DIR ${CMAKE_CURRENT_SOURCE_DIR}/data)

# One test executable per library folder; files are picked up by glob.
function(rvdsim_test_suite name)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${name}/*.cpp)
  if(NOT sources)
    return()
  endif()
  add_executable(test_${name} ${sources})
  target_link_libraries(test_${name} PRIVATE ${ARGN} GTest::gtest_main nlohmann_json::nlohmann_json)
  target_compile_definitions(test_${name} PRIVATE
    RVDSIM_TEST_DATA_DIR="${RVDSIM_TEST_DATA_DIR}"
    RVDSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(test_${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

rvdsim_test_suite(common rvd_common)
rvdsim_test_suite(link rvd_link)
rvdsim_test_suite(sim rvd_sim)
rvdsim_test_suite(gnc rvd_gnc)
rvdsim_test_suite(integration rvd_mission)

# Command-line behaviour: one-line errors and exit codes, complete run folders.
set(expect ${CMAKE_CURRENT_SOURCE_DIR}/cli/expect.sh)
set(nominal ${PROJECT_SOURCE_DIR}/config/nominal.yaml)
add_test(NAME cli.bad_override_type
  COMMAND ${expect} 2 "^rvdsim: --set sim.seed=abc: sim.seed must be an integer" --
          $<TARGET_FILE:rvdsim> run ${nominal} --no-plot --set sim.seed=abc)
add_test(NAME cli.missing_key_in_file
  COMMAND ${expect} 2 "bad_keys.yaml:3:3: sim.duration_s is required$" --
          $<TARGET_FILE:rvdsim> run ${CMAKE_CURRENT_SOURCE_DIR}/cli/bad_keys.yaml --no-plot)
add_test(NAME cli.unknown_key_in_file
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/typo_in_file.sh ${expect} $<TARGET_FILE:rvdsim> ${nominal})
add_test(NAME cli.missing_file
  COMMAND ${expect} 2 "no_such.yaml: cannot read file" --
          $<TARGET_FILE:rvdsim> run no_such.yaml --no-plot)
add_test(NAME cli.out_of_range
  COMMAND ${expect} 2 "^rvdsim: --set chaser.mass_kg=-5: chaser.mass_kg must be > 0 \\(got -5\\)$" --
          $<TARGET_FILE:rvdsim> run ${nominal} --no-plot --set chaser.mass_kg=-5)
add_test(NAME cli.dry_mass_above_wet
  COMMAND ${expect} 2 "^rvdsim: --set chaser.dry_mass_kg=3000: chaser.dry_mass_kg must be below chaser.mass_kg: the tank would start empty$" --
          $<TARGET_FILE:rvdsim> run ${nominal} --no-plot --set chaser.dry_mass_kg=3000)
add_test(NAME cli.eccentric_orbit_needs_nonlinear_truth
  COMMAND ${expect} 2 "orbit.eccentricity needs sim.truth: nonlinear" --
          $<TARGET_FILE:rvdsim> run ${nominal} --no-plot --set sim.truth=cw --set orbit.eccentricity=0.001)
add_test(NAME cli.short_run_with_plots
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/plot_run.sh $<TARGET_FILE:rvdsim> ${PROJECT_SOURCE_DIR})
add_test(NAME cli.compare
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/compare.sh $<TARGET_FILE:rvdsim> ${PROJECT_SOURCE_DIR})
# Hostile YAML (docs/scenario.md, "Limits, anchors and aliases"): recursive
# aliases, a lone ',', billion laughs, 50 MB, deep nesting, a 60 000-level
# --set path, merge keys, through run, --set and mc; overrides through an alias.
add_test(NAME cli.hostile_yaml
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/hostile_yaml.sh ${expect} $<TARGET_FILE:rvdsim> ${nominal})
set_tests_properties(cli.hostile_yaml PROPERTIES TIMEOUT 300)
set_tests_properties(cli.compare cli.bad_override_type cli.missing_key_in_file cli.unknown_key_in_file cli.missing_file
  cli.out_of_range cli.short_run_with_plots cli.dry_mass_above_wet
  cli.eccentric_orbit_needs_nonlinear_truth PROPERTIES TIMEOUT 300)

# Monte Carlo campaigns (docs/montecarlo.md): errors in the campaign file and
# options, a tiny campaign on two threads, one run re-run alone, resume.
set(campaign ${PROJECT_SOURCE_DIR}/config/montecarlo.yaml)
add_test(NAME cli.mc_bad_campaign
  COMMAND ${expect} 2 "bad_campaign.yaml:9:14: dispersions.configuration\\[0\\].sigma must be >= 0$" --
          $<TARGET_FILE:rvdsim> mc ${CMAKE_CURRENT_SOURCE_DIR}/cli/bad_campaign.yaml)
add_test(NAME cli.mc_bad_range
  COMMAND ${expect} 2 "^rvdsim: --run-range 5: must be a:b" --
          $<TARGET_FILE:rvdsim> mc ${campaign} --run-range 5)
add_test(NAME cli.mc_bad_run
  COMMAND ${expect} 2 "^rvdsim: --run 7: the campaign has 3 runs" --
          $<TARGET_FILE:rvdsim> mc ${campaign} --runs 3 --run 7)
add_test(NAME cli.mc_tiny_campaign
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/mc.sh $<TARGET_FILE:rvdsim> ${campaign})
set_tests_properties(cli.mc_bad_campaign cli.mc_bad_range cli.mc_bad_run cli.mc_tiny_campaign
  PROPERTIES TIMEOUT 300)
if(MPI_CXX_FOUND AND MPIEXEC_EXECUTABLE)
  add_test(NAME cli.mc_mpi
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/mc_mpi.sh ${MPIEXEC_EXECUTABLE} $<TARGET_FILE:rvdsim>
            ${campaign})
  set_tests_properties(cli.mc_mpi PROPERTIES TIMEOUT 300)
endif()

# The flight software over TCP (docs/link.md): the same run folder in process,
# over --link tcp and as two processes; link errors end both programs
# cleanly; the Python example client holds a station-keeping point. Every
# step of the scripts is bounded by `timeout` and by the programs' own
# link timeouts.
add_test(NAME cli.link_equivalence
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/link_equivalence.sh $<TARGET_FILE:rvdsim>
          $<TARGET_FILE:rvdgnc> ${nominal})
add_test(NAME cli.link_errors
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/link_errors.sh ${expect} $<TARGET_FILE:rvdsim>
          $<TARGET_FILE:rvdgnc> ${nominal})
add_test(NAME cli.example_client
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/example_client.sh $<TARGET_FILE:rvdsim>
          ${PROJECT_SOURCE_DIR} ${nominal})
set_tests_properties(cli.link_equivalence cli.link_errors cli.example_client PROPERTIES TIMEOUT 120)
