add_library(scm_engine STATIC dummy.cpp)
target_link_libraries(scm_engine PUBLIC scm_kernels)
