// The Panda in the scene: the URDF of PyPI's example-robot-data loaded by urdf-loader,
// drawn with its collision meshes (STL, a few kB each; the visual COLLADA meshes would be
// ~10 MB). Setting a configuration poses the arm; forward kinematics for the end-effector
// traces comes from the same URDF joint transforms.

import * as THREE from 'three';
import URDFLoader from 'urdf-loader';

const JOINTS = ['panda_joint1', 'panda_joint2', 'panda_joint3', 'panda_joint4',
  'panda_joint5', 'panda_joint6', 'panda_joint7'];
/**
 * The URDF's tool centre point, 0.2104 m along joint 7's axis past its frame; the course's
 * end effector (the service's) is 0.21 m, so the two agree within half a millimetre (the
 * page test checks 1 mm at the handout pose).
 */
const END_EFFECTOR_FRAME = 'panda_hand_tcp';
const FINGER_OPENING = 0.02;

/** Loads the arm; resolves once the URDF and every mesh it names have loaded. */
export function loadPanda(packageUrl) {
  return new Promise((resolve, reject) => {
    const manager = new THREE.LoadingManager();
    const loader = new URDFLoader(manager);
    loader.packages = { 'example-robot-data': packageUrl };
    loader.parseVisual = false;
    loader.parseCollision = true;
    let robot = null;
    let failed = null;
    manager.onError = (url) => { failed = new Error(`could not load ${url}`); };
    manager.onLoad = () => {
      if (failed) reject(failed);
      else if (robot) resolve(new Panda(robot));
    };
    loader.load(`${packageUrl}/robots/panda_description/urdf/panda.urdf`,
      (model) => { robot = model; }, undefined, reject);
  });
}

export class Panda {
  constructor(robot) {
    this.robot = robot;
    const material = new THREE.MeshStandardMaterial({ color: 0xf4f4f2, roughness: 0.55, metalness: 0.05 });
    const dark = new THREE.MeshStandardMaterial({ color: 0x3b3f45, roughness: 0.6 });
    robot.traverse((object) => {
      if (!object.isMesh) return;
      object.material = /hand|finger/.test(parentLinkName(object)) ? dark : material;
    });
    for (const name of JOINTS) robot.joints[name].ignoreLimits = true;
    robot.setJointValue('panda_finger_joint1', FINGER_OPENING);
    this.endEffector = robot.frames[END_EFFECTOR_FRAME];
  }

  /** Poses the arm at the seven joint values `q`. */
  setConfiguration(q) {
    JOINTS.forEach((name, i) => this.robot.setJointValue(name, q[i]));
  }

  /** The end effector's position [x, y, z] at `q` (leaves the arm posed there). */
  endEffectorAt(q) {
    this.setConfiguration(q);
    this.robot.updateMatrixWorld(true);
    const p = this.endEffector.getWorldPosition(new THREE.Vector3());
    return [p.x, p.y, p.z];
  }

  /** End-effector positions along a list of configurations; the arm ends posed at `restore`. */
  trace(configurations, restore) {
    const points = configurations.map((q) => this.endEffectorAt(q));
    if (restore) this.setConfiguration(restore);
    return points;
  }
}

function parentLinkName(object) {
  for (let o = object; o; o = o.parent) if (o.isURDFLink) return o.urdfName;
  return '';
}
