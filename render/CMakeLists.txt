# render: two libraries, split by what they need (docs/ARCHITECTURE.md).
#
#   render_core (core/)  no OpenGL: colour maps, the colour range, legends (colour bars) with
#                        their font (stb_truetype, DejaVu Sans), 8-bit
#                        images and PNG files, HDR environment maps with their sampling,
#                        prefiltering and SH projection, the Embree ray-traced shadow reference,
#                        and the display geometry built from subdiv (surface meshes, limit
#                        tessellations with their fields, the camera). Always built: the CLI's
#                        geometry commands (`curvature` for its legend) link it.
#   render_prt   (prt/)  precomputed radiance transfer, no GL (see below).
#   render       (gl/)   OpenGL 4.5 core through libepoxy: the headless EGL context, the GLFW
#                        window, shader programs, GPU buffers, shadow maps, environment
#                        lighting, the shading modules and the Renderer. Only with
#                        SUBDIV_HAVE_RENDER (SUBDIV_BUILD_RENDER and a GL stack present, cmake/render_deps.cmake).
find_package(embree 3 REQUIRED)
find_package(glm QUIET CONFIG)
find_library(STB_LIBRARY stb REQUIRED)
find_path(STB_INCLUDE_DIR stb_image_write.h PATH_SUFFIXES stb REQUIRED)

set(RENDER_CORE_HEADERS
  core/camera.h core/model_frame.h core/colormap.h core/color_scale.h core/color_bar.h core/text_font.h core/env_map.h
  core/env_prefilter.h core/sh_irradiance.h core/image.h core/limit_tessellation.h
  core/primitive_shapes.h core/ray_scene.h core/scene_geometry.h core/shadow_reference.h core/surface_mesh.h
  core/cage_tags.h core/field_distribution.h core/field_histogram.h core/surface_pick.h)
set(RENDER_CORE_SOURCES
  core/camera.cpp core/model_frame.cpp core/colormap.cpp core/colormap_tables.cpp core/color_scale.cpp core/color_bar.cpp core/text_font.cpp core/env_map.cpp
  core/env_prefilter.cpp core/sh_irradiance.cpp core/image.cpp core/limit_tessellation.cpp
  core/primitive_shapes.cpp core/ray_scene.cpp core/scene_geometry.cpp core/shadow_reference.cpp core/surface_mesh.cpp
  core/cage_tags.cpp core/field_distribution.cpp core/field_histogram.cpp core/surface_pick.cpp)
add_library(render_core STATIC ${RENDER_CORE_SOURCES} ${RENDER_CORE_HEADERS})
add_library(subdiv::render_core ALIAS render_core)
target_include_directories(render_core PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/subdiv>)
target_include_directories(render_core SYSTEM PUBLIC ${STB_INCLUDE_DIR})
target_link_libraries(render_core PUBLIC mesh subdiv Eigen3::Eigen embree TBB::tbb ${STB_LIBRARY})  # Eigen, glm: in its public headers
if(TARGET glm::glm)
  target_link_libraries(render_core PUBLIC glm::glm)
endif()
# glm: radians everywhere, depth range [-1, 1] (OpenGL default).
target_compile_definitions(render_core PUBLIC GLM_FORCE_RADIANS)

# render_prt (prt/): precomputed radiance transfer without GL: SH and Haar bases, the Embree
# precompute, the transfer cache and the CPU relighting (docs/PRT.md). Always built.
set(RENDER_PRT_HEADERS
  prt/haar_cube.h prt/prt_directions.h prt/prt_settings.h prt/relight.h prt/sh_basis.h prt/sparse_transfer.h
  prt/transfer.h prt/transfer_file.h)
set(RENDER_PRT_PRIVATE_HEADERS prt/internal/cpu_features.h)
set(RENDER_PRT_SOURCES
  prt/haar_cube.cpp prt/prt_directions.cpp prt/prt_settings.cpp prt/relight.cpp prt/sh_basis.cpp
  prt/sparse_transfer.cpp prt/sparse_transfer_io.cpp prt/transfer.cpp prt/transfer_file.cpp prt/internal/cpu_features.cpp)
add_library(render_prt STATIC ${RENDER_PRT_SOURCES} ${RENDER_PRT_HEADERS} ${RENDER_PRT_PRIVATE_HEADERS})
add_library(subdiv::render_prt ALIAS render_prt)
target_link_libraries(render_prt PUBLIC render_core)

if(SUBDIV_HAVE_RENDER)
  # PkgConfig::EPOXY, EGL, GLFW3, IMGUI: found by cmake/render_deps.cmake.
  set(RENDER_GL_HEADERS
    gl/blinn_phong.h gl/curvature_shading.h gl/env_lighting.h gl/env_shading.h
    gl/gl_context.h gl/gl_window.h gl/gpu_mesh.h gl/ground_bake.h gl/overlay.h gl/prt_shading.h gl/renderer.h
    gl/shader_program.h gl/shading_choice.h gl/shading_module.h gl/shadow_map.h gl/surface_shader.h
    gl/tone_map.h)
  set(RENDER_GL_SOURCES
    gl/blinn_phong.cpp gl/curvature_shading.cpp gl/env_lighting.cpp gl/env_shading.cpp
    gl/gl_context.cpp gl/gl_window.cpp gl/gpu_mesh.cpp gl/ground_bake.cpp gl/overlay.cpp gl/prt_shading.cpp gl/renderer.cpp
    gl/shader_program.cpp gl/shading_choice.cpp gl/shadow_map.cpp gl/surface_shader.cpp gl/tone_map.cpp)
  add_library(render STATIC ${RENDER_GL_SOURCES} ${RENDER_GL_HEADERS})
  add_library(subdiv::render ALIAS render)
  target_link_libraries(render PUBLIC render_core render_prt PkgConfig::EPOXY PkgConfig::EGL PkgConfig::GLFW3
                        PkgConfig::IMGUI)
endif()
subdiv_library_pch(render_core)
subdiv_library_pch(render_prt)
if(SUBDIV_HAVE_RENDER)
  subdiv_library_pch(render)
endif()
