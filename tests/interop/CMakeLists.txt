# Another vendor reads the topics: a Cyclone DDS subscriber (C, types from idl/skyshield.idl by Cyclone's idlc)
# against the Fast DDS services (README "Monitoring and other DDS vendors").
find_package(CycloneDDS CONFIG REQUIRED)
idlc_generate(TARGET skyshield_cyclone_types FILES ${PROJECT_SOURCE_DIR}/idl/skyshield.idl)
add_executable(cyclone_reader cyclone_reader.c)
target_link_libraries(cyclone_reader PRIVATE skyshield_cyclone_types CycloneDDS::ddsc m)
add_test(NAME cyclone_interop_integration_test
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cyclone_interop_test.sh $<TARGET_FILE:skyshield> $<TARGET_FILE:cyclone_reader>
                 ${PROJECT_SOURCE_DIR} 71)
set_tests_properties(cyclone_interop_integration_test PROPERTIES LABELS integration TIMEOUT 300)
