# The Cortex-M4 (STM32F4, the e-puck2's and QEMU's netduinoplus2) cross toolchain of Debian's gcc-arm-none-eabi, for
# the firmware (cpp/embedded/CMakeLists.txt, which make embedded builds) and for a CMake project built against the
# installed controller package: cmake -DCMAKE_TOOLCHAIN_FILE=THIS ... (a relative path is taken from the build
# folder, then from the source folder)
set(CMAKE_SYSTEM_NAME Generic)
set(CMAKE_SYSTEM_PROCESSOR arm)
set(CMAKE_C_COMPILER arm-none-eabi-gcc)
set(CMAKE_CXX_COMPILER arm-none-eabi-g++)
# no program is linked to test the compiler: a firmware links with its own start-up code and linker script
set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)
# the Cortex-M4 with its single-precision FPU, no guard on local statics (one thread), a section per function and
# per object, for the firmware's link to drop what it does not use (--gc-sections)
set(CMAKE_CXX_FLAGS_INIT "-mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16 -fno-threadsafe-statics -ffunction-sections -fdata-sections")
# headers and packages (Eigen's, evite's) come from the host's folders; programs run on the host
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE BOTH)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE BOTH)
