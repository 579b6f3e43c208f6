// node vrm_pose.mjs MODEL.vrm ANIMATION.vrma T1 [T2 ...]
// Loads MODEL.vrm with @pixiv/three-vrm and ANIMATION.vrma with @pixiv/three-vrm-animation, plays the VRM
// Animation on the model (createVRMAnimationClip -> AnimationMixer on the normalized bones -> the humanoid's
// update onto the raw bones) and, separately, MODEL.vrm's own first glTF animation on its raw nodes (plain
// GLTFLoader). Prints JSON: {"times": [...], "vrma": [{bone: [x,y,z,w] raw local rotation}], "clip": [...],
// "expressions": [{name: value 0..1 the VRM Animation gives it}], "meta_version": "0"|"1"}. Exit 1 with a message on stderr when a file does not load.
import fs from 'node:fs';

globalThis.self = globalThis;  // three's GLTFLoader looks for `self` (platform notes)
const THREE = await import('three');
const { GLTFLoader } = await import('three/examples/jsm/loaders/GLTFLoader.js');
const { VRMLoaderPlugin } = await import('@pixiv/three-vrm');
const { VRMAnimationLoaderPlugin, createVRMAnimationClip } = await import('@pixiv/three-vrm-animation');

const [, , modelPath, animationPath, ...timeArgs] = process.argv;
const times = timeArgs.map(Number);

function load(path, plugin) {
  const bytes = fs.readFileSync(path);
  const buffer = bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.byteLength);
  const loader = new GLTFLoader();
  if (plugin) loader.register(plugin);
  return new Promise((resolve, reject) => loader.parse(buffer, '', resolve, reject));
}

try {
  const gltf = await load(modelPath, (parser) => new VRMLoaderPlugin(parser));
  const vrm = gltf.userData.vrm;
  if (!vrm) throw new Error(`${modelPath}: three-vrm found no VRM in it`);
  const animation = await load(animationPath, (parser) => new VRMAnimationLoaderPlugin(parser));
  const vrmAnimation = animation.userData.vrmAnimations && animation.userData.vrmAnimations[0];
  if (!vrmAnimation) throw new Error(`${animationPath}: three-vrm-animation found no VRM Animation in it`);
  const clip = createVRMAnimationClip(vrmAnimation, vrm);
  const mixer = new THREE.AnimationMixer(vrm.scene);
  mixer.clipAction(clip).play();

  const bones = Object.keys(vrm.humanoid.humanBones).filter((b) => vrm.humanoid.getRawBoneNode(b));
  const plain = await load(modelPath, null);
  const plainMixer = new THREE.AnimationMixer(plain.scene);
  if (plain.animations.length) plainMixer.clipAction(plain.animations[0]).play();

  const out = { times, meta_version: vrm.meta.metaVersion, bones, vrma: [], clip: [], expressions: [] };
  const expressionNames = vrm.expressionManager ? Object.keys(vrm.expressionManager.expressionMap) : [];
  for (const t of times) {
    mixer.setTime(t);
    vrm.humanoid.update();
    plainMixer.setTime(t);
    const a = {}, c = {};
    for (const b of bones) {
      const raw = vrm.humanoid.getRawBoneNode(b);
      a[b] = raw.quaternion.toArray();
      const node = plain.scene.getObjectByName(raw.name);
      if (node) c[b] = node.quaternion.toArray();
    }
    const e = {};
    for (const name of expressionNames) e[name] = vrm.expressionManager.getValue(name);
    out.expressions.push(e);
    out.vrma.push(a);
    out.clip.push(c);
  }
  process.stdout.write(JSON.stringify(out) + '\n');
} catch (e) {
  process.stderr.write(`vrm_pose: ${e && e.message ? e.message : e}\n`);
  process.exit(1);
}
