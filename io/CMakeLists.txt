add_library(scm_io STATIC dummy.cpp)
target_link_libraries(scm_io PUBLIC scm_engine)
