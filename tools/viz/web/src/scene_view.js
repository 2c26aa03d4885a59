// The 3D view: world frame of the robot base, z up, metres. Draws one server frame at a time;
// every object lives in a named group, so the scene graph can be counted (sceneCounts).
import {
  AmbientLight, AxesHelper, BoxGeometry, BufferAttribute, BufferGeometry, Color, DirectionalLight, GridHelper, Group,
  InstancedMesh, Line, LineBasicMaterial, Matrix4, Mesh, MeshStandardMaterial, PerspectiveCamera, Scene, SphereGeometry,
  Vector3, WebGLRenderer,
} from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';
import { CapsulePool } from './capsule_pool.js';
import { ageColor, clearanceColor, rolloutColor } from './colors.js';

const kBackground = 0x111418;
const kMaxPlanPoints = 64;  // plan_t.MAX_STAGES
const kMaxRollouts = 16;  // rollouts_t.MAX_ROLLOUTS
const kMaxRolloutStages = 64;  // rollouts_t.MAX_STAGES

// Camera positions of the view presets, looking at the arm's workspace.
const kTarget = new Vector3(0.35, 0, 0.3);
const kPresets = {
  iso: new Vector3(-0.9, -1.9, 1.3),  // from behind the base: the person (+x) stays beyond the arm
  top: new Vector3(0.351, 0, 3.2),
  side: new Vector3(0.35, -2.8, 0.35),
  front: new Vector3(3.0, 0, 0.45),
};

export class SceneView {
  constructor(container) {
    this.container = container;
    this.renderer = new WebGLRenderer({ antialias: true });
    this.renderer.setPixelRatio(window.devicePixelRatio);
    this.renderer.setClearColor(kBackground);
    container.appendChild(this.renderer.domElement);

    this.scene = new Scene();
    this.camera = new PerspectiveCamera(45, 1, 0.02, 50);
    this.camera.up.set(0, 0, 1);
    this.controls = new OrbitControls(this.camera, this.renderer.domElement);  // orbit, pan (right drag), zoom
    this.controls.addEventListener('change', () => this.render());
    this.preset('iso');

    this.scene.add(new AmbientLight(0xffffff, 0.55));
    const sun = new DirectionalLight(0xffffff, 1.6);
    sun.position.set(2, -1.5, 3);
    this.scene.add(sun);
    const grid = new GridHelper(3, 30, 0x3b4656, 0x262e38);  // the table top, z = 0, 10 cm squares
    grid.rotation.x = Math.PI / 2;
    grid.name = 'table';
    this.scene.add(grid);
    const base = new AxesHelper(0.2);
    base.name = 'base';
    this.scene.add(base);

    this.robot = new CapsulePool('robot', {});
    this.human = new CapsulePool('human', {});
    this.inflation = new CapsulePool('human_inflation', { transparent: true, opacity: 0.18, depthWrite: false });
    this.predicted = new CapsulePool('human_predicted', { transparent: true, opacity: 0.3, depthWrite: false, color: 0xd946ef });
    this.sceneCapsules = new CapsulePool('scene_capsules', { color: 0x94a3b8 });
    this.sceneOther = new Group();
    this.sceneOther.name = 'scene_primitives';
    for (const pool of [this.robot, this.human, this.inflation, this.predicted, this.sceneCapsules]) this.scene.add(pool.group);
    this.scene.add(this.sceneOther);
    this.sceneKey = '';

    this.planGeometry = new BufferGeometry();
    this.planGeometry.setAttribute('position', new BufferAttribute(new Float32Array(3 * kMaxPlanPoints), 3));
    this.planGroup = new Group();
    this.planGroup.name = 'plan';
    this.planGroup.add(new Line(this.planGeometry, new LineBasicMaterial({ color: 0x60a5fa })));
    // One small sphere per stage as well: a WebGL line is a pixel wide whatever the zoom.
    this.planDots = new InstancedMesh(new SphereGeometry(0.007, 10, 6), new MeshStandardMaterial({ color: 0x93c5fd }), kMaxPlanPoints);
    this.planDots.count = 0;
    this.planGroup.add(this.planDots);
    this.dotMatrix = new Matrix4();
    this.scene.add(this.planGroup);
    this.planPoints = 0;

    // A handful of the planner's rollouts (only while the daemon publishes them): one line each,
    // coloured by weight and survival, fainter the less they survive.
    this.rolloutGroup = new Group();
    this.rolloutGroup.name = 'rollouts';
    this.rolloutLines = [];
    for (let i = 0; i < kMaxRollouts; ++i) {
      const geometry = new BufferGeometry();
      geometry.setAttribute('position', new BufferAttribute(new Float32Array(3 * kMaxRolloutStages), 3));
      const line = new Line(geometry, new LineBasicMaterial({ transparent: true }));
      line.visible = false;
      this.rolloutLines.push(line);
      this.rolloutGroup.add(line);
    }
    this.scene.add(this.rolloutGroup);

    // A recording's whole TCP path, drawn once.
    this.trail = new Line(new BufferGeometry(), new LineBasicMaterial({ color: 0xfb923c }));
    this.trail.name = 'trail';
    this.scene.add(this.trail);

    this.goal = new Group();
    this.goal.name = 'goal';
    this.goal.add(new AxesHelper(0.12));
    this.goalTolerance = new Mesh(new SphereGeometry(1, 16, 10), new MeshStandardMaterial({ color: 0xfacc15, wireframe: true }));
    this.goal.add(this.goalTolerance);
    this.goal.visible = false;
    this.scene.add(this.goal);

    this.tmp = new Color();
    new ResizeObserver(() => this.resize()).observe(container);
    this.resize();
  }

  preset(name) {
    this.camera.position.copy(kPresets[name]);
    this.controls.target.copy(kTarget);
    this.controls.update();
    this.render();
  }

  resize() {
    const w = Math.max(1, this.container.clientWidth), h = Math.max(1, this.container.clientHeight);
    this.renderer.setSize(w, h, false);
    this.camera.aspect = w / h;
    this.camera.updateProjectionMatrix();
    this.render();
  }

  draw(frame) {
    const margin = frame.margin_m;
    const robot = frame.robot;
    this.robot.update(robot ? robot.capsules : [], (row, i, c) => clearanceColor(row[7], margin, c));

    const human = frame.human;
    const humanRows = human ? human.capsules : [];
    const color = human ? ageColor(human.age_s, human.max_age_s, this.tmp).clone() : this.tmp;
    this.human.update(humanRows, (row, i, c) => c.copy(color));
    this.inflation.update(human && human.inflation_m > 0.002 ? humanRows : [], (row, i, c) => c.copy(color),
      human ? human.inflation_m : 0);
    this.predicted.update(human ? human.predicted : [], () => {});

    this.drawScene(frame.scene);
    this.drawPlan(frame.plan);
    this.drawRollouts(frame.rollouts);
    this.drawGoal(frame.goal);
    this.render();
  }

  drawScene(scene) {
    this.sceneCapsules.update(scene.capsules, () => {});
    // Spheres and boxes change only with a new scene: rebuilt then, not every frame.
    const key = JSON.stringify([scene.spheres, scene.boxes]);
    if (key === this.sceneKey) return;
    this.sceneKey = key;
    this.sceneOther.clear();
    const material = new MeshStandardMaterial({ color: 0x94a3b8, transparent: true, opacity: 0.85 });
    for (const [x, y, z, r] of scene.spheres) {
      const m = new Mesh(new SphereGeometry(r, 24, 16), material);
      m.position.set(x, y, z);
      this.sceneOther.add(m);
    }
    for (const [x, y, z, qw, qx, qy, qz, hx, hy, hz] of scene.boxes) {
      const m = new Mesh(new BoxGeometry(2 * hx, 2 * hy, 2 * hz), material);
      m.position.set(x, y, z);
      m.quaternion.set(qx, qy, qz, qw);
      this.sceneOther.add(m);
    }
  }

  drawPlan(plan) {
    const path = plan ? plan.tcp_path.slice(0, kMaxPlanPoints) : [];
    const positions = this.planGeometry.attributes.position;
    path.forEach((p, i) => {
      positions.setXYZ(i, p[0], p[1], p[2]);
      this.planDots.setMatrixAt(i, this.dotMatrix.makeTranslation(p[0], p[1], p[2]));
    });
    this.planDots.count = path.length;
    this.planDots.instanceMatrix.needsUpdate = true;
    this.planDots.computeBoundingSphere();
    positions.needsUpdate = true;
    this.planGeometry.setDrawRange(0, path.length);
    this.planGeometry.computeBoundingSphere();
    this.planPoints = path.length;
  }

  drawRollouts(rollouts) {
    const paths = rollouts ? rollouts.paths.slice(0, kMaxRollouts) : [];
    const maxWeight = rollouts ? Math.max(0, ...rollouts.weight) : 0;
    this.rolloutLines.forEach((line, r) => {
      const path = r < paths.length ? paths[r].slice(0, kMaxRolloutStages) : [];
      line.visible = path.length > 1;
      if (!line.visible) return;
      const positions = line.geometry.attributes.position;
      path.forEach((p, i) => positions.setXYZ(i, p[0], p[1], p[2]));
      positions.needsUpdate = true;
      line.geometry.setDrawRange(0, path.length);
      line.geometry.computeBoundingSphere();
      const survival = rollouts.survival[r];
      rolloutColor(rollouts.weight[r], maxWeight, survival, line.material.color);
      line.material.opacity = 0.3 + 0.7 * Math.min(1, Math.max(0, survival));
    });
  }

  drawTrail(points) {
    this.trail.geometry.setAttribute('position', new BufferAttribute(new Float32Array(points.flat()), 3));
    this.trail.geometry.computeBoundingSphere();
    this.render();
  }

  drawGoal(goal) {
    this.goal.visible = !!goal;
    if (!goal) return;
    const [x, y, z] = goal.p_world_tcp;
    const [w, qx, qy, qz] = goal.quat_wxyz;
    this.goal.position.set(x, y, z);
    this.goal.quaternion.set(qx, qy, qz, w);
    this.goalTolerance.visible = goal.tolerance_m !== null;
    if (goal.tolerance_m !== null) this.goalTolerance.scale.setScalar(goal.tolerance_m);
  }

  render() {
    this.renderer.render(this.scene, this.camera);
  }

  // Visible capsules and primitives per group, counted in the scene graph itself.
  sceneCounts() {
    const counts = {};
    for (const group of this.scene.children) {
      if (!group.name) continue;
      let n = 0;
      group.traverseVisible((o) => { if (o.userData.capsule || (o.isMesh && o.parent === this.sceneOther)) ++n; });
      counts[group.name] = n;
    }
    counts.plan = this.planGeometry.drawRange.count === Infinity ? 0 : this.planGeometry.drawRange.count;
    counts.rollouts = this.rolloutLines.filter((line) => line.visible).length;
    counts.goal = this.goal.visible ? 1 : 0;
    return counts;
  }

  // Share of the canvas that is not background, and how many distinct colours (4 bits per
  // channel) it shows: a blank or single-colour canvas is a failed draw.
  canvasStats() {
    this.render();  // the drawing buffer is only readable in the task that drew it
    const w = 160, h = 90;
    const probe = document.createElement('canvas');
    probe.width = w;
    probe.height = h;
    const ctx = probe.getContext('2d');
    ctx.drawImage(this.renderer.domElement, 0, 0, w, h);
    const px = ctx.getImageData(0, 0, w, h).data;
    const bgRgb = [(kBackground >> 16) & 0xff, (kBackground >> 8) & 0xff, kBackground & 0xff];  // sRGB on screen
    let lit = 0;
    const colours = new Set();
    for (let i = 0; i < px.length; i += 4) {
      if (Math.abs(px[i] - bgRgb[0]) + Math.abs(px[i + 1] - bgRgb[1]) + Math.abs(px[i + 2] - bgRgb[2]) > 24) ++lit;
      colours.add(((px[i] >> 4) << 8) | ((px[i + 1] >> 4) << 4) | (px[i + 2] >> 4));
    }
    return { lit_fraction: lit / (w * h), distinct_colors: colours.size };
  }
}
