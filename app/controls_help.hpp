#pragma once
// Every mouse gesture and key the app knows, in one text (spec/app.md APP-38): Help ▸ Controls
// shows it and `scenemark-app --help` prints it, so neither can fall behind the other.

namespace sm::app {

inline const char* controls_help() {
  return "Mouse\n"
         "  Left drag: orbit · middle drag: pan (right drag too, unless a tool is on: then it orbits)\n"
         "  Wheel: zoom toward the cursor · click: pick a region\n"
         "  Shift+drag or M then drag: merge the regions under the stroke\n"
         "  Alt+drag or E then drag: extract the supervertices under the stroke into a new region\n"
         "  Ctrl+drag or S then drag: split the region under the stroke, its ends apart\n"
         "  While dragging, what the stroke will touch is drawn cyan; Esc cancels the stroke\n"
         "Keys (anywhere but in a text field)\n"
         "  1 … 9: give the picked region the label pinned to that key (Labels ▸ Key… pins one)\n"
         "  M / E / S: merge / extract / split tool on (the same key again, or Esc: navigate)\n"
         "  Delete: clear the picked region's label\n"
         "  F2 RGB · F3 supervertices · F4 regions · F5 labels · F6 wireframe · F7 hide labelled regions\n"
         "  Home: fit · Ctrl+0 corner view · Ctrl+7 top · Ctrl+1 front · Ctrl+3 side\n"
         "  Ctrl+G: go to the largest unlabelled region · PgUp / PgDn: previous / next frame\n"
         "  Ctrl+Z: undo · Ctrl+Shift+Z or Ctrl+Y: redo (in a text field: its typing)\n"
         "  Ctrl+S: save · Ctrl+O: open · Ctrl+I: import a mesh · Ctrl+Shift+I: import a ScanNet scan · Ctrl+Q: quit";
}

}  // namespace sm::app
