# Offscreen rendering: OSMesa + Dear ImGui draw lists (+ an instanced disk layer) -> PNG.
# ImGui's OpenGL3 backend is compiled here from the source libimgui-dev ships as
# documentation, with a custom loader: the prebuilt one opens libGL.so.1, which knows nothing
# of the OSMesa context (stack-notes.md). OpenGL::GL is deliberately not linked.
set(imgui_backends /usr/share/doc/libimgui-dev/examples/backends)
add_library(rockdem_render
  animation.cpp
  canvas.cpp
  offscreen.cpp
  packing_view.cpp
  plot.cpp
  png.cpp
  primitives.cpp
  ${imgui_backends}/imgui_impl_opengl3.cpp
)
add_library(rockdem::render ALIAS rockdem_render)
rockdem_include_root(rockdem_render render)
target_include_directories(rockdem_render PUBLIC /usr/include/imgui/backends)
set_source_files_properties(${imgui_backends}/imgui_impl_opengl3.cpp PROPERTIES
  COMPILE_DEFINITIONS IMGUI_IMPL_OPENGL_LOADER_CUSTOM
  COMPILE_OPTIONS "-include;${CMAKE_CURRENT_SOURCE_DIR}/gl.h;-w")
find_package(ZLIB REQUIRED)
find_package(GIF REQUIRED)
find_package(JPEG REQUIRED)
target_link_libraries(rockdem_render PUBLIC rockdem::sim PkgConfig::IMGUI PkgConfig::STB PRIVATE PkgConfig::OSMESA ZLIB::ZLIB GIF::GIF JPEG::JPEG
                      rockdem_options)
