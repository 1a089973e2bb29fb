// The spatial arm with three.js: links as capsules between the joint frames, the constraint
// surface (plane, sphere or line), the desired path, the tool's trail and the contact force
// arrows (true and estimated), scaled in N. Z is up; drag to orbit, wheel to zoom.
import {
  AmbientLight, ArrowHelper, BufferAttribute, BufferGeometry, CapsuleGeometry, Color,
  CylinderGeometry, DirectionalLight, DoubleSide, GridHelper, Line, LineBasicMaterial,
  LineDashedMaterial, Mesh, MeshStandardMaterial, PerspectiveCamera, PlaneGeometry, Quaternion,
  Scene, SphereGeometry, Vector3, WebGLRenderer,
} from "three";
import { OrbitControls } from "three/examples/jsm/controls/OrbitControls.js";
import { COLORS } from "./colors.js";

const UP = new Vector3(0, 1, 0);
const v3 = (p) => new Vector3(p[0], p[1], p[2]);

function lineOf(points, material) {
  const g = new BufferGeometry();
  g.setAttribute("position", new BufferAttribute(new Float32Array(points.flat()), 3));
  const l = new Line(g, material);
  l.computeLineDistances();
  return l;
}

export class Arm3D {
  constructor(container, scene) {
    this.sceneInfo = scene;
    this.container = container;
    this.renderer = new WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
    this.renderer.setPixelRatio(devicePixelRatio);
    container.appendChild(this.renderer.domElement);
    this.scene = new Scene();
    this.scene.background = new Color("#fbfcfd");
    this.scene.add(new AmbientLight(0xffffff, 1.4));
    const sun = new DirectionalLight(0xffffff, 2.0);
    sun.position.set(2, -3, 4);
    this.scene.add(sun);
    const { min, max } = scene.bounds;
    const c = v3(min).add(v3(max)).multiplyScalar(0.5);
    const size = v3(max).sub(v3(min)).length();
    this.camera = new PerspectiveCamera(40, 1, size / 100, size * 20);
    this.camera.up.set(0, 0, 1);
    this.camera.position.copy(c).add(new Vector3(0.7 * size, -0.85 * size, 0.5 * size));
    this.controls = new OrbitControls(this.camera, this.renderer.domElement);
    this.controls.target.copy(c);
    this.controls.addEventListener("change", () => this.render());
    const grid = new GridHelper(Math.ceil(size * 2), Math.ceil(size * 2) * 4, 0xc8ccd2, 0xe3e6ea);
    grid.rotation.x = Math.PI / 2;
    this.scene.add(grid);
    this.addSurface(scene.surface, c, size);
    this.linkMat = new MeshStandardMaterial({ color: COLORS.link, metalness: 0.1, roughness: 0.6 });
    this.jointMat = new MeshStandardMaterial({ color: "#dfe3ea", metalness: 0.1, roughness: 0.5 });
    this.radius = Math.max(0.012, size * 0.02);
    this.links = [];
    this.joints = [];
    this.tool = new Mesh(new SphereGeometry(this.radius * 0.6, 16, 12),
      new MeshStandardMaterial({ color: COLORS.tool }));
    this.scene.add(this.tool);
    this.arrowF = new ArrowHelper(UP, new Vector3(), 1, new Color(COLORS.force).getHex());
    this.arrowFhat = new ArrowHelper(UP, new Vector3(), 1, new Color(COLORS.estimate).getHex());
    // drawn over the arm (the push on a downward tool runs along the last link)
    for (const a of [this.arrowF, this.arrowFhat]) {
      a.renderOrder = 10;
      for (const part of [a.line, a.cone]) part.material.depthTest = false;
    }
    this.scene.add(this.arrowF, this.arrowFhat);
    this.resize();
    window.addEventListener("resize", () => this.resize());
  }

  addSurface(sf, c, size) {
    if (!sf) return;
    const mat = new MeshStandardMaterial({ color: "#9aa5b1", transparent: true, opacity: 0.35,
      side: DoubleSide, depthWrite: false });
    if (sf.type === "plane") {
      const n = v3(sf.normal).normalize();
      const p0 = v3(sf.anchor);
      const m = new Mesh(new PlaneGeometry(size * 0.9, size * 0.9), mat);
      m.quaternion.setFromUnitVectors(new Vector3(0, 0, 1), n);
      m.position.copy(p0);
      this.scene.add(m);
    } else if (sf.type === "sphere") {
      const m = new Mesh(new SphereGeometry(sf.radius, 48, 32), mat);
      m.position.copy(v3(sf.center));
      this.scene.add(m);
    } else if (sf.type === "line") {
      const d = v3(sf.direction).normalize();
      const m = new Mesh(new CylinderGeometry(size * 0.004, size * 0.004, size * 1.5, 12),
        new MeshStandardMaterial({ color: COLORS.surface }));
      m.quaternion.setFromUnitVectors(UP, d);
      m.position.copy(v3(sf.anchor));
      this.scene.add(m);
    }
  }

  resize() {
    const box = this.container.getBoundingClientRect();
    const w = Math.max(200, box.width), h = Math.max(200, box.height);
    this.renderer.setSize(w, h);
    this.camera.aspect = w / h;
    this.camera.updateProjectionMatrix();
    this.render();
  }

  // One run's paths: desired (dashed) and the trail (drawn up to the current frame).
  setRun(anim) {
    if (this.pathD) this.scene.remove(this.pathD, this.trail);
    this.pathD = lineOf(anim.path_d, new LineDashedMaterial({ color: COLORS.desired, dashSize: 0.01, gapSize: 0.007 }));
    this.trail = lineOf(anim.trail, new LineBasicMaterial({ color: COLORS.trail }));
    this.scene.add(this.pathD, this.trail);
    for (const m of [...this.links, ...this.joints]) this.scene.remove(m);
    this.links = [];
    this.joints = [];
    this.anim = anim;
  }

  placeLinks(joints) {
    for (let i = 0; i + 1 < joints.length; ++i) {
      const a = v3(joints[i]), b = v3(joints[i + 1]);
      const len = a.distanceTo(b);
      if (!this.links[i]) {
        const r = this.radius * (i === joints.length - 2 ? 0.55 : 1 - 0.35 * i / joints.length);
        this.links[i] = new Mesh(new CapsuleGeometry(r, Math.max(len, 1e-6), 6, 16), this.linkMat);
        this.joints[i] = new Mesh(new SphereGeometry(r * 1.25, 16, 12), this.jointMat);
        this.scene.add(this.links[i], this.joints[i]);
      }
      const L = this.links[i];
      L.visible = len > 1e-6;
      L.position.copy(a).add(b).multiplyScalar(0.5);
      if (L.visible) L.quaternion.copy(new Quaternion().setFromUnitVectors(UP, b.clone().sub(a).normalize()));
      this.joints[i].position.copy(a);
    }
  }

  // shift: sideways offset [m] so that the true and the estimated arrow both show
  setArrow(arrow, at, F, shift = 0) {
    const len = F ? Math.hypot(F[0], F[1], F[2]) * this.sceneInfo.force_scale : 0;
    arrow.visible = len > 1e-6;
    if (!arrow.visible) return;
    // the surface's push on the tool (-F), from the tool point
    const d = v3(F).normalize().negate();
    const side = new Vector3().crossVectors(d, Math.abs(d.z) < 0.9 ? new Vector3(0, 0, 1) : new Vector3(1, 0, 0)).normalize();
    arrow.position.copy(at).addScaledVector(side, shift);
    arrow.setDirection(d);
    arrow.setLength(len, Math.min(0.3 * len, 0.04), Math.min(0.15 * len, 0.02));
  }

  draw(anim, k, frame) {
    if (anim !== this.anim) this.setRun(anim);
    this.placeLinks(frame.joints);
    const tool = v3(frame.tool);
    this.tool.position.copy(tool);
    this.trail.geometry.setDrawRange(0, k + 1);
    const two = frame.F && frame.Fhat, off = two ? this.radius * 0.8 : 0;
    this.setArrow(this.arrowF, tool, frame.F, -off);
    this.setArrow(this.arrowFhat, tool, frame.Fhat, off);
    this.render();
    const p = tool.clone().project(this.camera);
    const box = this.renderer.domElement;
    this.drawnTool = [(p.x + 1) / 2 * box.clientWidth, (1 - p.y) / 2 * box.clientHeight];
  }

  render() { this.renderer.render(this.scene, this.camera); }
}
