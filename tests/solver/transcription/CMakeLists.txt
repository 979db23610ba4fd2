vertiplan_add_gtest(NAME scp_transcription_test
  SOURCES transcription_test.cc LIBS vertiplan_solver)
