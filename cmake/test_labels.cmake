# ctest labels for the tests gtest_discover_tests finds in nullspace_tests
# (included by ctest after the discovered tests, see CMakeLists.txt).
#
#   unit      one unit of the library, in memory (the default)
#   accuracy  hold-out figures against fixed thresholds on seeded data
#   e2e       runs the `nullspace` app (or a script) as a user would
#   slow      a few seconds or more; left out of the fast tier
#
# The fast tier is `ctest -LE slow` (scripts/test.sh --fast). A test whose
# name matches no pattern below is a unit test. Patterns are regular
# expressions on the ctest name `Suite.Test` (parameterised: `P/Suite.Test/N`).

set(nullspace_e2e_patterns
  "^App\\." "^AppWithModel\\." "^SimulateApp\\." "^PlotScript\\."
  "^PolicyApp\\." "^AtomicOutput\\." "^HostileInput\\." "^EdgeCase\\."
  "^GenerateCommandTest\\." "^PotentialEndToEnd\\." "^ForceCommandTest\\."
  "^CsvMalformed\\.App" "^ProblemFile\\.App" "^GenerateSpecFileTest\\.Command"
  "^VersionTest\\.App" "^MpiSolve\\." "^RawAppTest\\." "^RobotReplay\\.Simulate"
  "^PredictColumns\\.")
set(nullspace_accuracy_patterns
  "^SeedAccuracyTest\\." "CclToy\\." "^PotentialSolverTest\\.AutoSettings"
  "^PolicyFit\\.RbfPolicyFits" "^PolicyFit\\.HuberLoss"
  "^SolverPathTest\\.RobustSparse" "^IntegrateTest\\.Fits"
  "^LargestNorm\\.Iterative" "^ComponentFitTest\\.LearnsTheCclToy"
  "^ConstraintFitTest\\.StateFormLearnsTheParabola"
  "^ConstraintFitTest\\.TaskFormSelects" "^RobotWeighting\\.PotentialFrom")
set(nullspace_slow_patterns
  "^SeedAccuracyTest\\.HuberLossResistsOutliers$"
  "^PlotScript\\.DrawsEveryFigureOfAnExperiment$")

function(nullspace_matches_any name out)
  foreach(pattern ${ARGN})
    if(name MATCHES "${pattern}")
      set(${out} TRUE PARENT_SCOPE)
      return()
    endif()
  endforeach()
  set(${out} FALSE PARENT_SCOPE)
endfunction()

foreach(test ${nullspace_tests_TESTS})
  set(labels)
  nullspace_matches_any("${test}" is_e2e ${nullspace_e2e_patterns})
  nullspace_matches_any("${test}" is_accuracy ${nullspace_accuracy_patterns})
  nullspace_matches_any("${test}" is_slow ${nullspace_slow_patterns})
  if(is_e2e)
    list(APPEND labels e2e)
  endif()
  if(is_accuracy)
    list(APPEND labels accuracy)
  endif()
  if(NOT labels)
    set(labels unit)
  endif()
  if(is_slow)
    list(APPEND labels slow)
  endif()
  set_tests_properties("${test}" PROPERTIES LABELS "${labels}")
endforeach()
