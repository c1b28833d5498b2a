# Offscreen rendering (OSMesa + Dear ImGui draw lists -> PNG) is the subject of the
# rendering issue; nothing is built here yet, and `sim` never depends on this folder.
