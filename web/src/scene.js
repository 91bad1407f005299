// The 3D view: renderer, camera with orbit controls, lights and floor grid, the scene's
// obstacles (boxes, turned boxes, cylinders, spheres, each at its pose), and the end-effector
// traces. World = the robot's base frame (z up, metres), the
// frame of the course maps and of the URDF, so nothing is converted.

import * as THREE from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';
import { boxObstacle } from './map_preview.js';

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

  /** Replaces the drawn obstacles by course boxes [x_min, y_min, z_min, x_max, y_max, z_max]. */
  setBoxes(boxes) {
    this.setObstacles(boxes.map(boxObstacle));
  }

  /**
   * Replaces the drawn obstacles: {type: 'box' | 'cylinder' | 'sphere', size | height +
   * radius | radius, position, orientation [x, y, z, w]} (see map_preview.js), each drawn as
   * a translucent solid and its outline.
   */
  setObstacles(obstacles) {
    disposeChildren(this.boxes, false);
    for (const obstacle of obstacles) {
      const geometry = obstacleGeometry(obstacle);
      const mesh = new THREE.Mesh(geometry, this.boxFill);
      const outline = new THREE.LineSegments(new THREE.EdgesGeometry(geometry, 20), this.boxEdges);
      const [x, y, z] = obstacle.position;
      const [qx, qy, qz, qw] = obstacle.orientation;
      for (const object of [mesh, outline]) {
        object.position.set(x, y, z);
        object.quaternion.set(qx, qy, qz, qw);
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

/** An obstacle's geometry in its own frame (a cylinder's axis along z, as MoveIt's). */
function obstacleGeometry(obstacle) {
  // A zero-thickness box still shows as a face and its outline.
  const thick = (v) => Math.max(v, 1e-4);
  if (obstacle.type === 'sphere') return new THREE.SphereGeometry(thick(obstacle.radius), 24, 16);
  if (obstacle.type === 'cylinder') {
    const geometry = new THREE.CylinderGeometry(thick(obstacle.radius), thick(obstacle.radius), thick(obstacle.height), 32);
    return geometry.rotateX(Math.PI / 2);
  }
  const [sx, sy, sz] = obstacle.size;
  return new THREE.BoxGeometry(thick(sx), thick(sy), thick(sz));
}

/** Removes a group's objects and frees their geometry (and materials they own). */
function disposeChildren(group, ownMaterials) {
  for (const child of [...group.children]) {
    group.remove(child);
    child.geometry?.dispose();
    if (ownMaterials) child.material?.dispose();
  }
}
