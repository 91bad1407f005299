// The 3D view: renderer, camera with orbit controls, lights and floor grid, the scene's
// boxes, and the end-effector traces. World = the robot's base frame (z up, metres), the
// frame of the course maps and of the URDF, so nothing is converted.

import * as THREE from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';

const BOX_COLOR = 0xd9534f;
export const PATH_COLOR = 0xf0a020;
export const TRAJECTORY_COLOR = 0x2a7ae2;

export class SceneView {
  constructor(container) {
    this.container = container;
    this.renderer = new THREE.WebGLRenderer({ antialias: true });
    this.renderer.setPixelRatio(window.devicePixelRatio);
    container.appendChild(this.renderer.domElement);

    this.scene = new THREE.Scene();
    this.scene.background = new THREE.Color(0xf3f5f8);
    this.camera = new THREE.PerspectiveCamera(45, 1, 0.01, 50);
    this.camera.up.set(0, 0, 1);
    this.camera.position.set(1.25, -1.15, 0.95);
    this.controls = new OrbitControls(this.camera, this.renderer.domElement);
    this.controls.target.set(0.25, 0, 0.35);
    this.controls.update();
    this.controls.addEventListener('change', () => this.render());

    const sky = new THREE.HemisphereLight(0xffffff, 0x8090a0, 2.2);
    sky.position.set(0, 0, 1);
    this.scene.add(sky);
    const sun = new THREE.DirectionalLight(0xffffff, 1.6);
    sun.position.set(2, -1, 3);
    this.scene.add(sun);
    const grid = new THREE.GridHelper(2, 20, 0x9aa4b0, 0xcdd3da);
    grid.rotation.x = Math.PI / 2;
    this.scene.add(grid);
    this.scene.add(new THREE.AxesHelper(0.15));

    this.boxFill = new THREE.MeshStandardMaterial({
      color: BOX_COLOR, transparent: true, opacity: 0.45, depthWrite: false,
    });
    this.boxEdges = new THREE.LineBasicMaterial({ color: BOX_COLOR });
    this.boxes = new THREE.Group();
    this.traces = new THREE.Group();
    this.scene.add(this.boxes, this.traces);

    new ResizeObserver(() => this.resize()).observe(container);
    this.resize();
  }

  resize() {
    const width = this.container.clientWidth;
    const height = this.container.clientHeight;
    if (width === 0 || height === 0) return;
    this.renderer.setSize(width, height, false);
    this.camera.aspect = width / height;
    this.camera.updateProjectionMatrix();
    this.render();
  }

  render() {
    this.renderer.render(this.scene, this.camera);
  }

  add(object) {
    this.scene.add(object);
    this.render();
  }

  /** Replaces the drawn boxes; each is [x_min, y_min, z_min, x_max, y_max, z_max]. */
  setBoxes(boxes) {
    disposeChildren(this.boxes, false);
    for (const [x0, y0, z0, x1, y1, z1] of boxes) {
      // A zero-thickness box still shows as a face and its outline.
      const geometry = new THREE.BoxGeometry(
        Math.max(x1 - x0, 1e-4), Math.max(y1 - y0, 1e-4), Math.max(z1 - z0, 1e-4));
      const mesh = new THREE.Mesh(geometry, this.boxFill);
      const outline = new THREE.LineSegments(new THREE.EdgesGeometry(geometry), this.boxEdges);
      for (const object of [mesh, outline]) {
        object.position.set((x0 + x1) / 2, (y0 + y1) / 2, (z0 + z1) / 2);
        this.boxes.add(object);
      }
    }
    this.render();
  }

  /** Replaces the end-effector traces: lists of [x, y, z] points and their colours. */
  setTraces(traces) {
    disposeChildren(this.traces, true);
    for (const { points, color } of traces) {
      if (points.length < 2) continue;
      const geometry = new THREE.BufferGeometry().setFromPoints(
        points.map(([x, y, z]) => new THREE.Vector3(x, y, z)));
      const line = new THREE.Line(geometry, new THREE.LineBasicMaterial({ color }));
      this.traces.add(line);
    }
    this.render();
  }
}

/** Removes a group's objects and frees their geometry (and materials they own). */
function disposeChildren(group, ownMaterials) {
  for (const child of [...group.children]) {
    group.remove(child);
    child.geometry?.dispose();
    if (ownMaterials) child.material?.dispose();
  }
}
