doline_add_test(test_error SOURCES test_error.c LIBS doline::io LABELS unit)
doline_add_test(test_gsl_guard SOURCES test_gsl_guard.c LIBS doline::io GSL::gsl LABELS unit)
doline_add_test(test_crc_atomic SOURCES test_crc_atomic.c LIBS doline::io LABELS unit)
doline_add_test(test_log_progress SOURCES test_log_progress.c LIBS doline::io LABELS unit)
doline_add_test(test_h5file SOURCES test_h5file.c LIBS doline::io LABELS unit)
doline_add_test(test_case SOURCES test_case.c LIBS doline::io LABELS unit)
doline_add_test(test_checkpoint SOURCES test_checkpoint.c LIBS doline::io LABELS unit)
doline_add_test(test_checkpoint_damage SOURCES test_checkpoint_damage.c LIBS doline::dem doline::io LABELS unit)

# Bad-input tests of the real `doline config --check`: each runs the program through
# run_check, which asserts the exit status, a one-line message containing FILE:LINE, the
# section and key and what is allowed, and that no sanitizer report appeared. (An expected
# text must not hold an unbalanced '[': CMake would not split the argument list there.)
add_executable(run_check run_check.c)
target_compile_options(run_check PRIVATE ${DOLINE_WARNINGS})
set(_data ${CMAKE_CURRENT_SOURCE_DIR}/data)
function(doline_config_check name status file)
  add_test(NAME config_check_${name} COMMAND run_check $<TARGET_FILE:doline> ${status} ${file} ${ARGN})
  set_tests_properties(config_check_${name} PROPERTIES LABELS unit TIMEOUT 60
    ENVIRONMENT "DOLINE_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endfunction()
doline_config_check(good 0 ${_data}/good.ini "good.ini: ok")
doline_config_check(minimal 0 ${_data}/minimal.ini "minimal.ini: ok")
# what doline run checks beyond the parser (the mode's keys and their relations)
doline_config_check(thickness_dem 2 ${_data}/thickness_dem.ini
  "thickness_dem.ini:20: [domain] thickness: 2 m: the DEM engine works per unit thickness")
doline_config_check(empty 2 ${_data}/empty.ini "empty.ini: empty case file")
doline_config_check(comments_only 2 ${_data}/comments_only.ini "comments_only.ini: empty case file")
doline_config_check(binary 2 ${_data}/binary.bin "binary.bin:1: binary data" "not a text case file")
doline_config_check(latin1 2 ${_data}/latin1.ini "latin1.ini:3: binary data (byte 0xe9")
doline_config_check(unterminated_section 2 ${_data}/unterminated_section.ini
  "unterminated_section.ini:5: unterminated section header" "material.mud'; allowed:")
doline_config_check(unknown_section 2 ${_data}/unknown_section.ini
  "unknown_section.ini:5: [materail.mud]: unknown section (did you mean [material.mud]?)" "allowed: case, domain")
doline_config_check(unknown_key 2 ${_data}/unknown_key.ini
  "unknown_key.ini:6: [material.mud] densty: unknown key (did you mean 'density'?)" "allowed: density,")
doline_config_check(duplicate_key 2 ${_data}/duplicate_key.ini
  "duplicate_key.ini:11: [material.mud] cohesion: duplicate key (first set on line 10)")
doline_config_check(duplicate_section 2 ${_data}/duplicate_section.ini
  "duplicate_section.ini:18: [case]: duplicate section (first on line 1)")
doline_config_check(missing_key 2 ${_data}/missing_key.ini
  "missing_key.ini:5: [material.mud] density: required key missing" "allowed: 100 kg/m^3 <= density <= 30000 kg/m^3")
doline_config_check(missing_section 2 ${_data}/missing_section.ini
  "missing_section.ini: [case]: required section missing")
doline_config_check(non_numeric 2 ${_data}/non_numeric.ini
  "non_numeric.ini:6: [material.mud] density: 'heavy' is not a number" "allowed:")
doline_config_check(not_integer 2 ${_data}/not_integer.ini
  "not_integer.ini:3: [case] seed: '1.5' is not an integer" "allowed: an integer, 0 <= seed")
doline_config_check(porosity_range 2 ${_data}/porosity_range.ini
  "porosity_range.ini:7: [material.mud] porosity: 1 is out of range; allowed: 0 < porosity < 1")
doline_config_check(negative_radius 2 ${_data}/negative_radius.ini
  "negative_radius.ini:7: [material.mud] radius_min: -0.2 m is out of range; allowed: 0 m < radius_min <= 50 m")
doline_config_check(unit_slip 2 ${_data}/unit_slip.ini
  "unit_slip.ini:7: [material.mud] radius_min: 320 m is out of range" "(did you mean 320 mm?)")
doline_config_check(wrong_unit 2 ${_data}/wrong_unit.ini
  "wrong_unit.ini:7: [material.mud] contact_modulus: unit 'm' is a length, expected a pressure; allowed: Pa, kPa, MPa, GPa")
doline_config_check(unknown_unit 2 ${_data}/unknown_unit.ini
  "unknown_unit.ini:7: [material.mud] contact_modulus: unknown unit 'Gpa' (did you mean GPa?)")
doline_config_check(bad_enum 2 ${_data}/bad_enum.ini
  "bad_enum.ini:3: [case] mode: 'hybird' is not a valid choice; allowed: hybrid, dem, bem")
doline_config_check(no_equals 2 ${_data}/no_equals.ini
  "no_equals.ini:6: [material.mud]: expected 'key = value', got 'density 2715'")
doline_config_check(outside_section 2 ${_data}/outside_section.ini
  "outside_section.ini:1: name: key outside any section")
doline_config_check(missing_path 2 ${_data}/missing_path.ini
  "missing_path.ini:4: [case] assembly: path 'no-such-assembly.h5' does not exist")
doline_config_check(radius_order 2 ${_data}/radius_order.ini
  "radius_order.ini:8: [material.mud] radius_max: 0.3 m must be larger than radius_min = 0.4 m")
doline_config_check(layer_material 2 ${_data}/layer_material.ini
  "layer_material.ini:14: [layer.all] material: no section [material.mdu] (did you mean 'mud'?)")
doline_config_check(layer_gap 2 ${_data}/layer_gap.ini
  "layer_gap.ini:20: [layer.deep] top: 120 m leaves a gap with the layer above")
doline_config_check(bem_missing 2 ${_data}/bem_missing.ini
  "bem_missing.ini:5: [material.mud] bem_modulus: required when [case] mode = hybrid")
doline_config_check(no_such_file 2 ${_data}/no-such-case.ini
  "no-such-case.ini: cannot open the case file: No such file or directory")
# Unreadable: a directory opens but cannot be read; a mode-000 file is refused too, except
# for root, who reads it anyway (that test is then skipped).
doline_config_check(unreadable_dir 2 ${_data} "data: cannot read the case file: Is a directory")
doline_config_check(unreadable_file 2 @unreadable "doline-unreadable-" ": cannot open the case file: Permission denied")
set_tests_properties(config_check_unreadable_file PROPERTIES SKIP_RETURN_CODE 77)

add_test(NAME config_defaults COMMAND doline config --defaults)
set_tests_properties(config_defaults PROPERTIES LABELS unit TIMEOUT 60
  PASS_REGULAR_EXPRESSION "\\[material\\.NAME\\].*\nradius_min = 0\\.24 m\n.*\\[output\\]")
