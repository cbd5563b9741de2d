find_package(fmt REQUIRED)

sparsebody_library(sparsebody_drv_device_log STATIC device_log.cpp device_log_source.cpp)
target_link_libraries(sparsebody_drv_device_log PUBLIC sparsebody_drivers PRIVATE fmt::fmt)
