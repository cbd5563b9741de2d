// The objects of the 3D view: the floor, a skeleton (the estimate or the source motion's
// truth) and a tracked device. Each builds its own three.js objects; the caller adds its
// group to the scene (and dispose() takes it out again), so that these need no scene of
// their own. World: right-handed, Y up, metres; device orientations are Hamilton (w, x, y, z).

import * as THREE from 'three';
import { isFiniteArray } from './stream_checks.js';

export const COLORS = {
  bone: 0x4fc3f7,
  joint: 0xb3e5fc,
  invalidBone: 0xff8a3d,
  invalidJoint: 0xffcc80,
  truth: 0xb8bec8,
  background: 0x14171c,
  gridCenter: 0x66758a,
  grid: 0x394250,
};

// The floor: size x size metres in cells x cells squares. A GridHelper whose lines are cut
// into one-cell segments: some WebGL implementations (SwiftShader, as in headless tests) drop
// a whole line that reaches behind the camera, which a 20 m line on the floor under the
// camera does.
export function floorGrid(size, cells) {
  const grid = new THREE.GridHelper(size, cells, COLORS.gridCenter, COLORS.grid);
  const half = size / 2;
  const step = size / cells;
  const centre = new THREE.Color(COLORS.gridCenter);
  const line = new THREE.Color(COLORS.grid);
  const positions = [];
  const colors = [];
  for (let i = 0; i <= cells; ++i) {
    const a = -half + i * step;
    const c = Math.abs(a) < step / 2 ? centre : line;
    for (let k = 0; k < cells; ++k) {
      const b0 = -half + k * step;
      const b1 = b0 + step;
      positions.push(a, 0, b0, a, 0, b1, b0, 0, a, b1, 0, a);
      for (let n = 0; n < 4; ++n) colors.push(c.r, c.g, c.b);
    }
  }
  grid.geometry.dispose();
  grid.geometry = new THREE.BufferGeometry();
  grid.geometry.setAttribute('position', new THREE.Float32BufferAttribute(positions, 3));
  grid.geometry.setAttribute('color', new THREE.Float32BufferAttribute(colors, 3));
  return grid;
}

// Shared by every skeleton (and so never disposed): unit shapes, scaled per mesh.
const boneGeometry = new THREE.CylinderGeometry(1, 1, 1, 10, 1, false); // unit, along +Y, centred
const jointGeometry = new THREE.SphereGeometry(1, 16, 12);
const UP = new THREE.Vector3(0, 1, 0);
const tmpA = new THREE.Vector3();
const tmpB = new THREE.Vector3();

// One skeleton: a sphere per joint and a cylinder from each joint to its parent.
export class SkeletonView {
  constructor(names, parents, { boneColor, jointColor, opacity = 1, boneRadius, jointRadius, renderOrder = 0 }) {
    this.parents = parents.slice();
    this.colors = { boneColor, jointColor };
    const transparent = opacity < 1;
    const material = (color) => new THREE.MeshStandardMaterial({
      color, roughness: 0.55, metalness: 0.0, transparent, opacity, depthWrite: !transparent,
    });
    this.boneMaterial = material(boneColor);
    this.jointMaterial = material(jointColor);
    this.group = new THREE.Group();
    this.group.renderOrder = renderOrder;
    this.joints = this.parents.map((_, i) => {
      const m = new THREE.Mesh(jointGeometry, this.jointMaterial);
      const r = names[i] === 'head' ? jointRadius * 2.4 : jointRadius;
      m.scale.setScalar(r);
      m.renderOrder = renderOrder;
      m.name = `joint:${names[i] ?? i}`;
      this.group.add(m);
      return m;
    });
    this.bones = this.parents.map((p, i) => {
      if (p < 0) return null;
      const m = new THREE.Mesh(boneGeometry, this.boneMaterial);
      m.renderOrder = renderOrder;
      m.name = `bone:${names[i] ?? i}`;
      m.userData.radius = boneRadius;
      this.group.add(m);
      return m;
    });
    this.valid = true;
  }

  // flat: 3 numbers per joint, world metres.
  setJoints(flat) {
    const n = this.joints.length;
    for (let i = 0; i < n; ++i) {
      this.joints[i].position.set(flat[3 * i], flat[3 * i + 1], flat[3 * i + 2]);
    }
    for (let i = 0; i < n; ++i) {
      const bone = this.bones[i];
      if (!bone) continue;
      const a = this.joints[this.parents[i]].position;
      const b = this.joints[i].position;
      tmpA.subVectors(b, a);
      const length = tmpA.length();
      if (length < 1e-6) {
        bone.visible = false;
        continue;
      }
      bone.visible = true;
      bone.position.addVectors(a, b).multiplyScalar(0.5);
      bone.quaternion.setFromUnitVectors(UP, tmpA.divideScalar(length));
      const r = bone.userData.radius;
      bone.scale.set(r, length, r);
    }
  }

  setValid(valid) {
    if (valid === this.valid) return;
    this.valid = valid;
    this.boneMaterial.color.setHex(valid ? this.colors.boneColor : COLORS.invalidBone);
    this.jointMaterial.color.setHex(valid ? this.colors.jointColor : COLORS.invalidJoint);
  }

  // The joints' world positions as drawn (after the frame's matrix update).
  readBack() {
    return this.joints.map((m) => {
      m.getWorldPosition(tmpB);
      return [tmpB.x, tmpB.y, tmpB.z];
    });
  }

  dispose() {
    this.group.removeFromParent();
    this.boneMaterial.dispose();
    this.jointMaterial.dispose();
  }
}

// One device: RGB axes (X red, Y green, Z blue) 10 cm long and a small marker at the origin.
// Hidden until set() is given a pose.
export class DeviceView {
  constructor(name) {
    this.name = name;
    this.group = new THREE.Group();
    this.group.name = `device:${name}`;
    this.axes = new THREE.AxesHelper(0.1);
    this.axes.material.transparent = true;
    this.axes.material.depthTest = false; // visible inside the head and hands
    this.axes.renderOrder = 10;
    this.group.add(this.axes);
    const headset = name === 'headset';
    this.markerMaterial = new THREE.MeshBasicMaterial({
      color: headset ? 0xffffff : 0xffe082, transparent: true, wireframe: headset,
    });
    const markerGeometry = headset ? new THREE.BoxGeometry(0.17, 0.09, 0.1) : new THREE.SphereGeometry(0.014, 10, 8);
    this.marker = new THREE.Mesh(markerGeometry, this.markerMaterial);
    this.group.add(this.marker);
    this.group.visible = false;
    this.state = null;
  }

  // device: a tick's {p, q, state}. False (and hidden) when p or q is not all finite numbers.
  set(device) {
    const p = device && device.p;
    const q = device && device.q;
    if (!isFiniteArray(p, 3) || !isFiniteArray(q, 4)) {
      this.group.visible = false;
      return false;
    }
    this.group.visible = true;
    this.group.position.set(p[0], p[1], p[2]);
    this.group.quaternion.set(q[1], q[2], q[3], q[0]).normalize(); // Hamilton (w, x, y, z)
    const state = device.state;
    if (state !== this.state) {
      this.state = state;
      const lost = state === 'lost';
      this.axes.material.opacity = lost ? 0.22 : 1;
      this.markerMaterial.opacity = lost ? 0.2 : (state === 'extrapolated' ? 0.7 : 1);
    }
    return true;
  }

  // The device's world position as drawn, or null while it is hidden.
  readBack() {
    if (!this.group.visible) return null;
    this.group.getWorldPosition(tmpB);
    return [tmpB.x, tmpB.y, tmpB.z];
  }

  dispose() {
    this.group.removeFromParent();
    this.axes.dispose();
    this.marker.geometry.dispose();
    this.markerMaterial.dispose();
  }
}
