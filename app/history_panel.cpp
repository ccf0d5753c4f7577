#include "app/history_panel.hpp"

#include <wx/datetime.h>
#include <wx/settings.h>

#include <algorithm>

#include "app/ui_text.hpp"

namespace sm::app {

namespace {
enum Column { column_number, column_mark, column_title, column_author, column_time };
}

HistoryPanel::HistoryPanel(wxWindow* parent, const DocumentSession& session, std::function<void(std::size_t)> jump)
    : wxListCtrl(parent, wxID_ANY, wxDefaultPosition, wxDefaultSize, wxLC_REPORT | wxLC_VIRTUAL | wxLC_SINGLE_SEL),
      session_(session) {
  AppendColumn("#", wxLIST_FORMAT_RIGHT, 36);
  AppendColumn("", wxLIST_FORMAT_CENTER, 22);
  AppendColumn("Change", wxLIST_FORMAT_LEFT, 160);
  AppendColumn("Author", wxLIST_FORMAT_LEFT, 70);
  AppendColumn("Time", wxLIST_FORMAT_LEFT, 96);
  unreachable_.SetTextColour(wxSystemSettings::GetColour(wxSYS_COLOUR_GRAYTEXT));
  // APP-36: the Change column takes whatever width the others leave, so titles are not cut off.
  Bind(wxEVT_SIZE, [this](wxSizeEvent& e) {
    e.Skip();
    const int rest = GetClientSize().x - GetColumnWidth(column_number) - GetColumnWidth(column_mark) -
                     GetColumnWidth(column_author) - GetColumnWidth(column_time);
    SetColumnWidth(column_title, std::max(120, rest - 4));
  });
  Bind(wxEVT_LIST_ITEM_ACTIVATED, [jump = std::move(jump)](wxListEvent& e) {
    if (e.GetIndex() >= 0) jump(static_cast<std::size_t>(e.GetIndex()));
  });
}

void HistoryPanel::document_changed() {
  // Virtual: rows are read on demand, so a history of thousands of changes costs nothing here
  // beyond the one pass that finds each row's point.
  points_ = session_.is_open() ? session_.history().change_points() : std::vector<std::optional<std::size_t>>{};
  current_point_ = session_.is_open() ? session_.history().current_point() : 0;
  const long n = static_cast<long>(points_.size());
  SetItemCount(n);
  Refresh();
  if (n > 0) EnsureVisible(n - 1);
}

wxString HistoryPanel::OnGetItemText(long item, long column) const {
  if (!session_.is_open()) return {};
  const auto& changes = session_.history().changes();
  if (item < 0 || static_cast<std::size_t>(item) >= changes.size()) return {};
  const ops::Change& c = changes[static_cast<std::size_t>(item)];
  switch (column) {
    case column_number: return wxString::Format("%ld", item);  // APP-36: as `scenemark log` numbers them
    case column_mark: return point_of(static_cast<std::size_t>(item)) == current_point_ ? ui("▶") : wxString();
    case column_title: return wxString::FromUTF8(c.title);
    case column_author: return wxString::FromUTF8(c.author);
    case column_time: return wxDateTime(static_cast<wxLongLong>(c.time_ms)).Format("%d %b %H:%M");  // the full time: `scenemark log`
    default: return {};
  }
}

wxItemAttr* HistoryPanel::OnGetItemAttr(long item) const {
  return item >= 0 && point_of(static_cast<std::size_t>(item)) ? nullptr : &unreachable_;
}

}  // namespace sm::app
