# gaitlab_add_plugin(NAME name KIND kind SOURCES src...)
#   Builds a gaitlab plugin module: a shared library named gaitlab-<kind>-<name>.so, linked
#   to gaitlab::core, written into the plugin directory of the build tree.
function(gaitlab_add_plugin)
  cmake_parse_arguments(ARG "" "NAME;KIND;OUTPUT_DIRECTORY" "SOURCES;LIBRARIES" ${ARGN})
  if(NOT ARG_NAME OR NOT ARG_KIND OR NOT ARG_SOURCES)
    message(FATAL_ERROR "gaitlab_add_plugin needs NAME, KIND and SOURCES")
  endif()
  set(kinds physics terrain gait controller analyser)
  if(NOT ARG_KIND IN_LIST kinds)
    message(FATAL_ERROR "gaitlab_add_plugin: KIND must be one of ${kinds}, not ${ARG_KIND}")
  endif()
  set(target gaitlab_${ARG_KIND}_${ARG_NAME})
  add_library(${target} MODULE ${ARG_SOURCES})
  if(TARGET gaitlab::core)
    target_link_libraries(${target} PRIVATE gaitlab::core ${ARG_LIBRARIES})
  else()
    target_link_libraries(${target} PRIVATE gaitlab_core ${ARG_LIBRARIES})
  endif()
  if(NOT ARG_OUTPUT_DIRECTORY)
    if(DEFINED GAITLAB_BUILD_PLUGIN_DIR)
      set(ARG_OUTPUT_DIRECTORY ${GAITLAB_BUILD_PLUGIN_DIR})
    else()
      set(ARG_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/plugins)
    endif()
  endif()
  set_target_properties(${target} PROPERTIES
    PREFIX "" OUTPUT_NAME gaitlab-${ARG_KIND}-${ARG_NAME}
    LIBRARY_OUTPUT_DIRECTORY ${ARG_OUTPUT_DIRECTORY}
    CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
  # Unresolved symbols are caught when the module is linked, not when it is loaded (except
  # where the sanitizer runtime lives only in the executable: clang's, GAITLAB_FUZZ).
  if(NOT GAITLAB_PLUGIN_ALLOW_UNDEFINED)
    target_link_options(${target} PRIVATE -Wl,--no-undefined)
  endif()
  # MODULE.manifest beside it: what it offers, read by plugin discovery without opening it.
  if(TARGET gaitlab_manifest)
    set(manifest_tool gaitlab_manifest)  # gaitlab's own build
  elseif(TARGET gaitlab::manifest)
    set(manifest_tool gaitlab::manifest)  # against the installed package
  endif()
  if(manifest_tool)
    add_custom_command(TARGET ${target} POST_BUILD
      COMMAND ${manifest_tool} $<TARGET_FILE:${target}> VERBATIM)
  endif()
  set(GAITLAB_LAST_PLUGIN_TARGET ${target} PARENT_SCOPE)
endfunction()
