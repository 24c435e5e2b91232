// The take's 3D skeleton (take.bvh) in a three.js view: turn it with a finger (OrbitControls),
// pinch to zoom. showFrame(i) poses it as the BVH's frame i exactly (no interpolation), so that
// it matches the video frame shown beside it.
import * as THREE from '/vendor/three/three.module.js';
import { BVHLoader } from '/vendor/three/BVHLoader.js';
import { OrbitControls } from '/vendor/three/OrbitControls.js';

const kBoneRadius = 0.025;  // metres (the BVH is in metres, y up)
const colors = { left: 0x2f7de1, right: 0xe8772e, middle: 0xd0d0d0 };

function side(name) {
  if (name.startsWith('left')) return 'left';
  if (name.startsWith('right')) return 'right';
  return 'middle';
}

// A limb from `bone` to each child, a ball at each joint: children of the bones, so that they
// move with them and nothing is recomputed per frame.
function dress(bones) {
  const materials = {};
  for (const [k, c] of Object.entries(colors))
    materials[k] = new THREE.MeshLambertMaterial({ color: c });
  const joint = new THREE.SphereGeometry(kBoneRadius * 1.5, 12, 8);
  const up = new THREE.Vector3(0, 1, 0);
  for (const bone of bones) {
    if (bone.name === 'ENDSITE') continue;
    const material = materials[side(bone.name)];
    bone.add(new THREE.Mesh(joint, material));
    for (const child of bone.children) {
      if (!child.isBone) continue;
      const length = child.position.length();
      if (length < 1e-4) continue;
      const limb = new THREE.Mesh(
        new THREE.CylinderGeometry(kBoneRadius, kBoneRadius, length, 10), material);
      limb.position.copy(child.position).multiplyScalar(0.5);
      limb.quaternion.setFromUnitVectors(up, child.position.clone().normalize());
      bone.add(limb);
    }
  }
}

export class SkeletonView {
  // Throws when the browser has no WebGL.
  constructor(canvas, bvh) {
    this.canvas = canvas;
    // preserveDrawingBuffer: the picture stays readable after it is shown (the browser test
    // reads its pixels; a screenshot from the phone's menu works too).
    this.renderer = new THREE.WebGLRenderer({ canvas, antialias: true,
                                              preserveDrawingBuffer: true });
    this.renderer.setPixelRatio(Math.min(window.devicePixelRatio, 2));
    this.scene = new THREE.Scene();
    this.scene.background = new THREE.Color(0x1b1d22);
    this.scene.add(new THREE.HemisphereLight(0xffffff, 0x404040, 2.5));
    const sun = new THREE.DirectionalLight(0xffffff, 1.5);
    sun.position.set(1, 3, 2);
    this.scene.add(sun);

    const root = bvh.skeleton.bones[0];
    this.scene.add(root);
    dress(bvh.skeleton.bones);
    const byName = new Map(bvh.skeleton.bones.map((b) => [b.name, b]));
    this.tracks = bvh.clip.tracks.map((track) => {
      const [name, property] = track.name.split('.');
      return { target: byName.get(name)[property], values: track.values,
               size: track.getValueSize() };
    });
    const times = bvh.clip.tracks[0].times;
    this.frames = times.length;
    this.frameTime = times.length > 1 ? times[1] - times[0] : 1 / 30;

    this.camera = new THREE.PerspectiveCamera(40, 1, 0.05, 100);
    this.controls = new OrbitControls(this.camera, canvas);
    this.controls.addEventListener('change', () => { this.dirty = true; });
    this.showFrame(0);
    this.frameTheDancer(root);
    new ResizeObserver(() => this.resize()).observe(canvas.parentElement);
    this.resize();
  }

  // The camera in front of the dancer's first pose, the floor under the lowest joint.
  frameTheDancer(root) {
    root.updateMatrixWorld(true);
    const box = new THREE.Box3();
    const p = new THREE.Vector3();
    root.traverse((o) => { if (o.isBone) box.expandByPoint(o.getWorldPosition(p)); });
    const center = box.getCenter(new THREE.Vector3());
    const height = Math.max(box.max.y - box.min.y, 1.0);
    const floor = new THREE.GridHelper(4, 8, 0x666666, 0x3a3a3a);
    floor.position.set(center.x, box.min.y, center.z);
    this.scene.add(floor);
    this.camera.position.set(center.x + 0.3 * height, center.y + 0.3 * height,
                             center.z + 1.9 * height);
    this.controls.target.copy(center);
    this.controls.update();
  }

  showFrame(i) {
    const frame = Math.min(Math.max(i, 0), this.frames - 1);
    if (frame === this.frame) return;
    this.frame = frame;
    for (const t of this.tracks) t.target.fromArray(t.values, frame * t.size);
    this.canvas.dataset.frame = String(frame);
    this.dirty = true;
  }

  resize() {
    const { clientWidth: w, clientHeight: h } = this.canvas.parentElement;
    if (w === 0 || h === 0) return;
    this.renderer.setSize(w, h, false);
    this.camera.aspect = w / h;
    this.camera.updateProjectionMatrix();
    this.dirty = true;
  }

  // Draws only when something moved: a phone's battery lasts a rehearsal.
  render() {
    if (!this.dirty) return;
    this.dirty = false;
    this.renderer.render(this.scene, this.camera);
  }
}

export async function loadSkeleton(canvas, url) {
  const bvh = await new BVHLoader().loadAsync(url);
  return new SkeletonView(canvas, bvh);
}
