// The parts of three.js the cfree viewer uses, bundled into one IIFE that sets the global
// `CFREE_THREE` (crates/cfree/assets/viewer/build-three.sh builds it).
export {
  AmbientLight, BoxGeometry, BufferAttribute, BufferGeometry, CapsuleGeometry, Color,
  CylinderGeometry, DirectionalLight, DoubleSide, Float32BufferAttribute, GridHelper, Group,
  Line, LineBasicMaterial, LineSegments, Mesh, MeshBasicMaterial, MeshPhongMaterial,
  PerspectiveCamera, Points, PointsMaterial, Quaternion, Scene, SphereGeometry, Vector3,
  WebGLRenderer, EdgesGeometry, MOUSE,
} from 'three';
export { OrbitControls } from 'three/addons/controls/OrbitControls.js';
