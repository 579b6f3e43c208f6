#include "app/gui/live_link_line.h"

#include <imgui.h>

#include "app/gui/live_widgets.h"
#include "app/gui/ui_script.h"

namespace tangible::app {

namespace {

constexpr const char* kLinkTip =
    "Messages of the bound joint parts that arrived, out of those they sent (a gap in a part's sequence\n"
    "numbers is a lost message; the same count as the 'lost' column).\n"
    "Good: above 99%. Short losses (up to 100 ms) are bridged by interpolation between genuine\n"
    "samples; longer silences are marked as gaps in the take (red on its timeline).";
}  // namespace

void draw_link_quality(const LivePanelState& s) {
  if (!s.session || !s.session->bound()) return;
  const LinkQuality& q = s.session->link_quality();
  const double received = 100.0 * q.received_fraction();
  const ImVec4 colour = received >= 99.0   ? ImVec4(0.4f, 1, 0.4f, 1)
                        : received >= 95.0 ? ImVec4(1, 0.8f, 0.3f, 1)
                                           : ImVec4(1, 0.4f, 0.3f, 1);
  ImGui::PushStyleColor(ImGuiCol_Text, colour);
  // The decoder's figures (device gaps, not the window's own frame stalls): messages that arrived, samples
  // recovered from the next message, samples lost for good, and the longest interval between two samples of
  // one part.
  ImGui::TextWrapped(
      "Link: %.1f%% of messages received; %llu samples recovered, %llu lost; longest device gap "
      "%.0f ms",
      received, static_cast<unsigned long long>(q.samples_recovered),
      static_cast<unsigned long long>(q.samples_lost), 1000.0 * q.longest_device_gap);
  ImGui::PopStyleColor();
  item_tooltip(kLinkTip);
  publish_item_point("live.link");
  if (ScriptRegistry& r = script_registry(); r.active()) {
    r.publish("live.link_received", received);  // percent
    r.publish("live.link_lost", static_cast<double>(q.lost));
    r.publish("live.samples_lost", static_cast<double>(q.samples_lost));
    r.publish("live.device_gaps", static_cast<double>(q.device_gaps));
  }
}

}  // namespace tangible::app
