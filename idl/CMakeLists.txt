# Wire types (IDL) for the components; see issue "DDS component service".
# Cyclone DDS 0.10 (Debian: C API only): idlc generates C types and topic descriptors. Every
# type's extensibility is written in etde_msgs.idl itself (@final), so idlc needs no flag and
# any other IDL 4 compiler reads the same types (tests/interop checks idlc and fastddsgen).
find_package(CycloneDDS REQUIRED)
# idlc_generate makes an INTERFACE target whose generated .c would be compiled into every
# consumer; etde_idl compiles it once into a static library instead.
idlc_generate(TARGET etde_idl_generated FILES etde_msgs.idl)
add_library(etde_idl STATIC)
target_link_libraries(etde_idl PRIVATE etde_idl_generated PUBLIC CycloneDDS::ddsc)
target_include_directories(etde_idl PUBLIC ${CMAKE_CURRENT_BINARY_DIR})
