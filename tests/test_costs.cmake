# Relative costs of the longest tests (seconds under the sanitizers, rounded), so that ctest -j
# schedules them first on a clean checkout; see tests/CMakeLists.txt.
set_tests_properties(
  KillSafety.RunsKilledAtRandomMomentsLeaveOnlyCompleteFilesAndResumeToTheSameResult
  PROPERTIES COST 240)
set_tests_properties(Fitting.PerElementFitPlacesTheInclusion PROPERTIES COST 25)
