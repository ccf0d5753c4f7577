// The menu bar: every item does what it says (no placeholders), and Undo / Redo name what they
// will revert ("Undo Merge 2 regions"), read from the history.
#include <wx/aboutdlg.h>
#include <wx/config.h>
#include <wx/dirdlg.h>
#include <wx/filedlg.h>
#include <wx/menu.h>
#include <wx/msgdlg.h>

#include <filesystem>

#include "app/ui_text.hpp"
#include "app/controls_help.hpp"
#include "app/coverage.hpp"
#include "app/error_dialog.hpp"
#include "app/segment_dialog.hpp"
#include "app/main_frame.hpp"

namespace sm::app {

namespace {
enum MenuId {
  id_import = wxID_HIGHEST + 1,
  id_import_scannet,
  id_label_load,
  id_color_rgb,
  id_color_supervertex,
  id_color_region,
  id_color_label,
  id_wireframe,
  id_hide_labelled,
  id_fit,
  id_view_top,
  id_view_front,
  id_view_side,
  id_view_iso,
  id_largest_unlabelled,
  id_frame_previous,
  id_frame_next,
  id_segment,
  id_search,
  id_guided_merge,
  id_project,
  id_label_new,
  id_label_rename,
  id_label_recolor,
  id_label_delete,
  id_label_clear,
  id_controls,
};

constexpr const char* kDocumentFilter = "scenemark documents (*.smk)|*.smk|Meshes (*.ply;*.obj)|*.ply;*.PLY;*.obj;*.OBJ";
constexpr const char* kMeshFilter = "Meshes (*.ply;*.obj)|*.ply;*.PLY;*.obj;*.OBJ";
}  // namespace

void MainFrame::build_menus() {
  auto* file = new wxMenu;
  file->Append(wxID_OPEN, ui("&Open…\tCtrl+O"), "Open a document (.smk) or a mesh (imported beside itself)");
  file->Append(id_import, ui("&Import mesh…\tCtrl+I"), "Create a new document from a PLY or OBJ mesh");
  file->Append(id_import_scannet, ui("Import &ScanNet scan…\tCtrl+Shift+I"),
               "Create a new document from a ScanNet scan folder (mesh, segments, aggregation)");
  recent_menu_ = new wxMenu;
  file->AppendSubMenu(recent_menu_, "Open &recent");
  file->AppendSeparator();
  file->Append(wxID_SAVE, "&Save\tCtrl+S", "Write every change into the file (folds the journal)");
  file->Append(wxID_SAVEAS, ui("Save &as…\tCtrl+Shift+S"));
  file->AppendSeparator();
  file->Append(wxID_EXIT, "&Quit\tCtrl+Q", "Quit (unsaved changes stay safe in the journal)");

  auto* edit = new wxMenu;
  edit->Append(wxID_UNDO, "&Undo\tCtrl+Z");
  wxMenuItem* redo = edit->Append(wxID_REDO, "&Redo\tCtrl+Shift+Z");
  redo->AddExtraAccel(wxAcceleratorEntry(wxACCEL_CTRL, 'Y', wxID_REDO));

  auto* view = new wxMenu;
  view->AppendRadioItem(id_color_rgb, "Colour by &RGB\tF2");
  view->AppendRadioItem(id_color_supervertex, "Colour by &supervertex\tF3");
  view->AppendRadioItem(id_color_region, "Colour by re&gion\tF4");
  view->AppendRadioItem(id_color_label, "Colour by &label\tF5");
  view->Check(id_color_region, true);
  view->AppendSeparator();
  view->AppendCheckItem(id_wireframe, "&Wireframe\tF6");
  view->AppendCheckItem(id_hide_labelled, "&Hide labelled regions (show only unlabelled)\tF7");
  view->AppendSeparator();
  view->Append(id_fit, "&Fit\tHome");
  view->Append(id_view_iso, "&Corner view\tCtrl+0");
  view->Append(id_view_top, "&Top view\tCtrl+7");
  view->Append(id_view_front, "&Front view\tCtrl+1");
  view->Append(id_view_side, "&Side view\tCtrl+3");
  view->AppendSeparator();
  view->Append(id_largest_unlabelled, "Go to largest &unlabelled region\tCtrl+G");
  view->AppendSeparator();
  view->Append(id_frame_previous, "&Previous frame\tPgUp");
  view->Append(id_frame_next, "&Next frame\tPgDn");

  auto* tools = new wxMenu;
  tools->Append(id_segment, ui("&Segment automatically…"), ui("Graph segmentation and MRF grouping (paper §5), in the background"));
  tools->Append(id_search, ui("Search for &objects like the template"), ui("The Search tab's Search (paper §7), in the background"));
  tools->Append(id_guided_merge, ui("&Guided merge from the selection"), ui("The Search tab's Guided merge"));
  tools->Append(id_project, ui("&Project regions into the frames"),
                ui("The Frame tab's Project: every frame's mask (paper §8), in the background"));

  auto* labels = new wxMenu;
  labels->Append(id_label_new, ui("&New label…"));
  labels->Append(id_label_rename, ui("&Rename label…"));
  labels->Append(id_label_recolor, ui("Re&colour label…"));
  labels->Append(id_label_delete, "&Delete label");
  labels->Append(id_label_load, ui("&Load label table (ScanNet TSV)…"));
  labels->AppendSeparator();
  labels->Append(id_label_clear, "&Clear the selected region's label\tDelete");

  auto* help = new wxMenu;
  help->Append(id_controls, "&Controls");
  help->Append(wxID_ABOUT, "&About scenemark");

  auto* bar = new wxMenuBar;
  bar->Append(file, "&File");
  bar->Append(edit, "&Edit");
  bar->Append(view, "&View");
  bar->Append(tools, "&Tools");
  bar->Append(labels, "&Labels");
  bar->Append(help, "&Help");
  SetMenuBar(bar);

  recent_.UseMenu(recent_menu_);
  recent_.Load(*wxConfigBase::Get());
  Bind(wxEVT_MENU, [this](wxCommandEvent& e) {
    const wxString path = recent_.GetHistoryFile(static_cast<size_t>(e.GetId() - wxID_FILE1));
    open_path(path.utf8_string());
  }, wxID_FILE1, wxID_FILE9);
}

void MainFrame::import_dialog(bool scannet) {
  std::filesystem::path source;
  if (scannet) {
    wxDirDialog folder(this, "Import a ScanNet scan folder", "", wxDD_DEFAULT_STYLE | wxDD_DIR_MUST_EXIST);
    if (folder.ShowModal() != wxID_OK) return;
    source = folder.GetPath().utf8_string();
  } else {
    wxFileDialog mesh(this, "Import a mesh", "", "", kMeshFilter, wxFD_OPEN | wxFD_FILE_MUST_EXIST);
    if (mesh.ShowModal() != wxID_OK) return;
    source = mesh.GetPath().utf8_string();
  }
  const auto suggested = DocumentSession::document_path_for(source);
  wxFileDialog target(this, "Create the document", wxString::FromUTF8(suggested.parent_path().string()),
                      wxString::FromUTF8(suggested.filename().string()), "scenemark documents (*.smk)|*.smk",
                      wxFD_SAVE | wxFD_OVERWRITE_PROMPT);
  if (target.ShowModal() != wxID_OK) return;
  wxBusyCursor busy;
  const std::filesystem::path document = target.GetPath().utf8_string();
  Status s = scannet ? session_.import_scannet(source, document) : session_.import_mesh(source, document);
  if (!s) return show_error(this, "Cannot import " + source.string(), s.error());
  recent_.AddFileToHistory(wxString::FromUTF8(session_.path().string()));
  status("Imported " + source.filename().string() +
         (session_.document().is_segmented() ? "" : " — Tools ▸ Segment automatically to start"));
  report_import_warnings();
  labels_->document_opened();
}

void MainFrame::update_menus() {
  wxMenuBar* bar = GetMenuBar();
  const bool open = session_.is_open();
  const bool can_undo = open && session_.history().can_undo();
  const bool can_redo = open && session_.history().can_redo();
  bar->SetLabel(wxID_UNDO, wxString::FromUTF8(can_undo ? "&Undo " + session_.history().undo_title() : "&Undo") + "\tCtrl+Z");
  bar->SetLabel(wxID_REDO,
                wxString::FromUTF8(can_redo ? "&Redo " + session_.history().redo_title() : "&Redo") + "\tCtrl+Shift+Z");
  bar->Enable(wxID_UNDO, can_undo);
  bar->Enable(wxID_REDO, can_redo);
  for (int id : {int(wxID_SAVE), int(wxID_SAVEAS), int(id_segment), int(id_search), int(id_guided_merge), int(id_fit), int(id_view_top), int(id_view_front),
                 int(id_view_side), int(id_view_iso), int(id_largest_unlabelled), int(id_label_new), int(id_label_rename),
                 int(id_label_recolor), int(id_label_delete), int(id_label_clear), int(id_label_load)})
    bar->Enable(id, open);
  const bool frames = open && !session_.document().frames().empty();
  bar->Enable(id_frame_previous, frames);
  bar->Enable(id_frame_next, frames);
  bar->Enable(id_project, frames);
}

void MainFrame::on_menu(wxCommandEvent& event) {
  switch (event.GetId()) {
    case wxID_OPEN: {
      wxFileDialog ask(this, "Open a document or a mesh", "", "", kDocumentFilter, wxFD_OPEN | wxFD_FILE_MUST_EXIST);
      if (ask.ShowModal() == wxID_OK) open_path(ask.GetPath().utf8_string());
      return;
    }
    case id_import: import_dialog(false); return;
    case id_import_scannet: import_dialog(true); return;
    case wxID_SAVE: save(); return;
    case wxID_SAVEAS: {
      if (!session_.is_open()) return;
      wxFileDialog ask(this, "Save the document as", wxString::FromUTF8(session_.folder().string()), "",
                       "scenemark documents (*.smk)|*.smk", wxFD_SAVE | wxFD_OVERWRITE_PROMPT);
      if (ask.ShowModal() != wxID_OK) return;
      std::filesystem::path path = ask.GetPath().utf8_string();
      if (path.extension().empty()) path += ".smk";
      if (Status s = session_.save_as(path); !s) return show_error(this, "Cannot save as " + path.string(), s.error());
      recent_.AddFileToHistory(wxString::FromUTF8(path.string()));
      status("Saved as " + path.filename().string());
      return;
    }
    case wxID_EXIT: Close(); return;
    case wxID_UNDO: undo(); return;
    case wxID_REDO: redo(); return;
    case id_color_rgb: view_->set_color_by(ops::ColorBy::rgb); return;
    case id_color_supervertex: view_->set_color_by(ops::ColorBy::supervertex); return;
    case id_color_region: view_->set_color_by(ops::ColorBy::region); return;
    case id_color_label: view_->set_color_by(ops::ColorBy::label); return;
    case id_wireframe: view_->set_wireframe(event.IsChecked()); return;
    case id_hide_labelled: view_->set_hide_labelled(event.IsChecked()); return;
    case id_fit: view_->fit(); return;
    case id_view_iso: view_->set_preset(OrbitCamera::Preset::iso); return;
    case id_view_top: view_->set_preset(OrbitCamera::Preset::top); return;
    case id_view_front: view_->set_preset(OrbitCamera::Preset::front); return;
    case id_view_side: view_->set_preset(OrbitCamera::Preset::side); return;
    case id_largest_unlabelled: {
      if (!session_.is_open()) return;
      if (auto r = largest_unlabelled_region(session_.document())) {
        view_->show_region(*r);
        pick(*r);
      } else {
        status("Every region is labelled");
      }
      return;
    }
    case id_frame_previous: frames_->step(-1); return;
    case id_frame_next: frames_->step(1); return;
    case id_segment: {
      if (!session_.is_open()) return;
      SegmentDialog ask(this, session_.document().is_segmented());
      if (ask.ShowModal() == wxID_OK) start_segmentation(ask.flags());
      return;
    }
    case id_search:
      show_tab(Tab::search);
      search_->start_search();
      return;
    case id_guided_merge:
      show_tab(Tab::search);
      search_->start_guided_merge();
      return;
    case id_project:
      show_tab(Tab::frame);
      frames_->start_projection();
      return;
    case id_label_new: labels_->create_label(); return;
    case id_label_rename: labels_->rename_label(); return;
    case id_label_recolor: labels_->recolor_label(); return;
    case id_label_delete: labels_->delete_label(); return;
    case id_label_load: labels_->load_labels(); return;
    case id_label_clear: assign_label(model::LabelId::none); return;
    case id_controls:
      wxMessageBox(ui(controls_help()), "Controls", wxOK | wxICON_INFORMATION, this);
      return;
    case wxID_ABOUT: {
      wxAboutDialogInfo info;
      info.SetName("scenemark");
      info.SetDescription("Segment and annotate reconstructed 3D indoor scenes.");
      wxAboutBox(info, this);
      return;
    }
    default: event.Skip();
  }
}

}  // namespace sm::app
