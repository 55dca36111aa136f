posebench_library(posebench_core
  SRCS atomic_file.cc camera.cc cancel.cc error.cc frame.cc object_classes.cc options_schema.cc parallel.cc progress.cc rigid3.cc text.cc
  DEPS Eigen3::Eigen fmt::fmt OpenMP::OpenMP_CXX)

# ThreadSanitizer build: GCC's libgomp is not instrumented, so TSan would report its barriers as
# races; ParallelFor runs the same dynamic schedule on std::thread there (core/parallel.cc).
if(POSEBENCH_TSAN)
  set_source_files_properties(parallel.cc PROPERTIES COMPILE_DEFINITIONS
    POSEBENCH_PARALLEL_STD_THREAD)
endif()

posebench_test(core_test
  SRCS frame_test.cc parallel_test.cc rigid3_test.cc object_classes_test.cc text_test.cc atomic_file_test.cc cancel_test.cc progress_test.cc
    json_fields_test.cc options_schema_test.cc
  DEPS posebench_core nlohmann_json::nlohmann_json
  TSAN)
posebench_install_library(posebench_core core)
