// The planar arm on a canvas: links between the joint frames, the constraint line, the desired
// path, the tool's trail and the contact force arrows (true and estimated), scaled in N.
import { COLORS } from "./colors.js";

export class Arm2D {
  constructor(container, scene) {
    this.scene = scene;
    this.canvas = document.createElement("canvas");
    container.appendChild(this.canvas);
    this.ctx = this.canvas.getContext("2d");
    this.resize();
    window.addEventListener("resize", () => this.resize());
  }

  resize() {
    const box = this.canvas.parentNode.getBoundingClientRect();
    this.w = Math.max(200, box.width);
    this.h = Math.max(200, box.height);
    this.canvas.width = this.w * devicePixelRatio;
    this.canvas.height = this.h * devicePixelRatio;
    this.canvas.style.width = this.w + "px";
    this.canvas.style.height = this.h + "px";
    const { min, max } = this.scene.bounds;
    const m = 30;
    this.s = Math.min((this.w - 2 * m) / (max[0] - min[0]), (this.h - 2 * m) / (max[1] - min[1]));
    this.ox = this.w / 2 - this.s * (min[0] + max[0]) / 2;
    this.oy = this.h / 2 + this.s * (min[1] + max[1]) / 2;
    if (this.last) this.draw(...this.last);
  }

  px(p) { return [this.ox + this.s * p[0], this.oy - this.s * p[1]]; }

  line(pts, color, width, dash) {
    const c = this.ctx;
    c.strokeStyle = color;
    c.lineWidth = width;
    c.setLineDash(dash || []);
    c.beginPath();
    pts.forEach((p, i) => { const [x, y] = this.px(p); if (i) c.lineTo(x, y); else c.moveTo(x, y); });
    c.stroke();
    c.setLineDash([]);
  }

  // An arrow of F [N] from the point from, shifted sideways by shift px (to show two at once).
  arrow(from, F, color, label, shift = 0) {
    // the surface's push on the tool (-F), from the tool point
    const k = this.scene.force_scale;
    const to = [from[0] - k * F[0], from[1] - k * F[1]];
    let [x0, y0] = this.px(from), [x1, y1] = this.px(to);
    const l0 = Math.hypot(x1 - x0, y1 - y0) || 1;
    const sx = (-(y1 - y0) / l0) * shift, sy = ((x1 - x0) / l0) * shift;
    x0 += sx; x1 += sx; y0 += sy; y1 += sy;
    const len = Math.hypot(x1 - x0, y1 - y0);
    const c = this.ctx;
    if (len < 1) {  // no force: the label alone
      c.fillStyle = color;
      c.font = "12px system-ui, sans-serif";
      c.fillText(label, x0 + 8, y0 + (shift > 0 ? 30 : 16));
      return;
    }
    const ux = (x1 - x0) / len, uy = (y1 - y0) / len;
    c.strokeStyle = c.fillStyle = color;
    c.lineWidth = 2.5;
    c.beginPath(); c.moveTo(x0, y0); c.lineTo(x1 - 9 * ux, y1 - 9 * uy); c.stroke();
    c.beginPath(); c.moveTo(x1, y1);
    c.lineTo(x1 - 11 * ux + 5 * uy, y1 - 11 * uy - 5 * ux);
    c.lineTo(x1 - 11 * ux - 5 * uy, y1 - 11 * uy + 5 * ux);
    c.closePath(); c.fill();
    c.font = "12px system-ui, sans-serif";
    c.textAlign = shift < 0 ? "right" : "left";
    c.fillText(label, x1 + (shift < 0 ? -8 : 8), y1 + 4);
    c.textAlign = "left";
  }

  // frame: {joints: [[x,y,z]...], tool, F, Fhat}; anim: the run's whole animation (paths, trail).
  draw(anim, k, frame) {
    this.last = [anim, k, frame];
    const c = this.ctx;
    c.setTransform(devicePixelRatio, 0, 0, devicePixelRatio, 0, 0);
    c.clearRect(0, 0, this.w, this.h);
    const sf = this.scene.surface;
    if (sf && sf.type === "line2d") {
      // the line n . p = c, the side the tool pushes on shaded
      const nl = Math.hypot(sf.n[0], sf.n[1]), n = [sf.n[0] / nl, sf.n[1] / nl];
      const p0 = [n[0] * sf.c, n[1] * sf.c], d = [-n[1], n[0]], L = 100, s = sf.side;
      const a = [p0[0] - L * d[0], p0[1] - L * d[1]], b = [p0[0] + L * d[0], p0[1] + L * d[1]];
      c.fillStyle = "#eceef1";
      c.beginPath();
      [a, b, [b[0] + s * L * n[0], b[1] + s * L * n[1]], [a[0] + s * L * n[0], a[1] + s * L * n[1]]]
        .forEach((p, i) => { const [x, y] = this.px(p); if (i) c.lineTo(x, y); else c.moveTo(x, y); });
      c.fill();
      this.line([a, b], COLORS.surface, 2);
      const { max } = this.scene.bounds;
      const [lx, ly] = this.px([Math.min(max[0], p0[0] + 0.9 * (max[0] - p0[0])), p0[1]]);
      c.fillStyle = COLORS.muted;
      c.font = "12px system-ui, sans-serif";
      c.fillText(sf.label || "constraint", Math.min(lx, this.w - 150), ly + (s > 0 ? -8 : 16));
    }
    this.line(anim.path_d, COLORS.desired, 4, [7, 5]);
    this.line(anim.trail.slice(0, k + 1), COLORS.trail, 1.5);
    // links and joints
    this.line(frame.joints, COLORS.link, 9);
    c.fillStyle = "#fff";
    c.strokeStyle = COLORS.link;
    c.lineWidth = 2;
    frame.joints.forEach((p, i) => {
      if (i === frame.joints.length - 1) return;
      const [x, y] = this.px(p);
      c.beginPath(); c.arc(x, y, i === 0 ? 8 : 6, 0, 2 * Math.PI); c.fill(); c.stroke();
    });
    const [tx, ty] = this.px(frame.tool);
    c.fillStyle = COLORS.tool;
    c.beginPath(); c.arc(tx, ty, 5, 0, 2 * Math.PI); c.fill();
    const two = frame.F && frame.Fhat;
    if (frame.F) this.arrow(frame.tool, frame.F, COLORS.force, `λ ${frame.lam.toFixed(2)} N`, two ? -5 : 0);
    if (frame.Fhat) this.arrow(frame.tool, frame.Fhat, COLORS.estimate, `λ̂ ${frame.lamHat.toFixed(2)} N`, 5);
    this.drawnTool = [tx, ty];
  }
}
