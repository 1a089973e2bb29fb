// Colours shared by the 2D and 3D views and their legend.
export const COLORS = {
  link: "#3b4a66", tool: "#111", trail: "#1f77b4", desired: "#2ca02c", force: "#d62728",
  estimate: "#ff9f1c", surface: "#868e96", muted: "#5b6475",
};
