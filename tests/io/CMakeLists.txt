etde_add_test(io_config_test SOURCES config_test.cc LIBS etde_io CLI11::CLI11 GTest::gmock
              LABELS io)
etde_add_test(io_recording_test SOURCES recording_test.cc LIBS etde_io GTest::gmock LABELS io)
