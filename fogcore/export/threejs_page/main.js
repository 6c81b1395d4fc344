// Written by `fogdesign export threejs`: the scene into a render target with a depth texture, then a
// full-screen pass that turns each depth into a world point and applies {{prefix}}apply (fog.glsl).
// URL options: ?time=T holds the time at T seconds; ?start=T plays from T; ?step=DT advances DT seconds
// a frame instead of the clock's time (frame-exact playing, for tests); ?probe=f writes f per pixel,
// ?probe=color the final sRGB colour before its 8-bit rounding (float32, rows top to bottom, base64)
// into <pre id="fog-probe"> and stops.
//
// Playing follows the clock. An animation that does not loop stops at its end, as the editor's
// timeline does (play then starts it again from 0 s); a looping one plays on, its tracks wrapping in
// fog.glsl while the wind keeps blowing (the format's loop), as does a design without an animation.
//
// The scene is lit as fogdesign's renderer lights it (fogcore/render/scene_pass.py): albedo *
// (ambient + sun colour * intensity * max(0, n . sun)). The glTF's materials become Lambert ones
// with the same colour, texture and vertex colours (its PBR materials add a specular lobe and a
// metalness fogdesign has not), and the lights carry a factor pi: three.js's lights are physical,
// its Lambert BRDF is albedo / pi. Both sides of every face are drawn and lit on the side in view, as
// fogdesign's scene pass does (a plane seen from below, an open shell: culled by a single-sided glTF
// material before).
//
// Far from the origin (CONFIG.origin not zero, a georeferenced scene): scene.glb holds positions
// relative to the world point CONFIG.origin (scene units), fog.glsl relative to CONFIG.fog_origin (the
// same, or zero for a design whose tracks a local frame cannot carry). The glTF scene is placed there
// (gltf.scene.position): three.js composes modelViewMatrix in float64 here, relative to the eye, before
// it uploads it in float32; and the fog gets the eye minus CONFIG.fog_origin, subtracted here in
// float64. The camera and the controls stay in world coordinates. World vertices or a world eye in
// float32 would move in steps of 0.5 units at 5e6.
import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';
import { GLTFLoader } from 'three/addons/loaders/GLTFLoader.js';

const CONFIG = {{config}};

const params = new URLSearchParams(location.search);
const probe = params.get('probe');
const heldTime = params.has('time') ? parseFloat(params.get('time')) : null;
const startTime = params.has('start') ? parseFloat(params.get('start')) : 0;
const fixedStep = params.has('step') ? parseFloat(params.get('step')) : null;
const [W, H] = CONFIG.size;
const status = document.getElementById('status');

try {
  await main();
} catch (error) {
  status.textContent = 'error: ' + error.message;
  document.getElementById('fog-probe').textContent = 'error: ' + error.message;
  throw error;
}

async function main() {
  const canvas = document.getElementById('view');
  const renderer = new THREE.WebGLRenderer({ canvas, antialias: false });
  renderer.setPixelRatio(1);
  renderer.setSize(W, H, false);

  const cam = CONFIG.camera;
  const camera = new THREE.PerspectiveCamera(cam.fov_y, W / H, cam.near, cam.far);
  camera.position.set(...cam.eye);
  camera.up.set(...cam.up);
  const controls = new OrbitControls(camera, canvas);
  controls.target.set(...cam.target);
  controls.update();

  const linear = (rgb) => new THREE.Color().setRGB(rgb[0], rgb[1], rgb[2], THREE.LinearSRGBColorSpace);
  const scene = new THREE.Scene();
  scene.background = linear(CONFIG.sky_color);
  scene.add(new THREE.AmbientLight(0xffffff, Math.PI * CONFIG.ambient));
  const sun = new THREE.DirectionalLight(linear(CONFIG.sun.color), Math.PI * CONFIG.sun.intensity);
  sun.position.set(...CONFIG.sun.direction.map((c) => 100 * c));
  scene.add(sun);
  const gltf = await new GLTFLoader().loadAsync('scene.glb');
  gltf.scene.traverse((node) => {
    if (!node.isMesh) return;
    const lambert = (m) => new THREE.MeshLambertMaterial({ color: m.color, map: m.map,
      vertexColors: m.vertexColors, side: THREE.DoubleSide, transparent: m.transparent, opacity: m.opacity });
    node.material = Array.isArray(node.material) ? node.material.map(lambert) : lambert(node.material);
  });
  gltf.scene.position.set(...CONFIG.origin);
  const fogOrigin = new THREE.Vector3(...CONFIG.fog_origin);
  scene.add(gltf.scene);
  const fogSource = await (await fetch('fog.glsl')).text();

  const depth = new THREE.DepthTexture(W, H, THREE.FloatType);
  depth.minFilter = depth.magFilter = THREE.NearestFilter;
  const sceneTarget = new THREE.WebGLRenderTarget(W, H, { type: THREE.HalfFloatType, depthTexture: depth,
    minFilter: THREE.NearestFilter, magFilter: THREE.NearestFilter });

  const material = new THREE.RawShaderMaterial({
    glslVersion: THREE.GLSL3,
    uniforms: {
      sceneColor: { value: sceneTarget.texture }, sceneDepth: { value: depth },
      projectionInverse: { value: new THREE.Matrix4() }, cameraRotation: { value: new THREE.Matrix3() },
      eye: { value: new THREE.Vector3() }, time: { value: 0 },
      sunDir: { value: new THREE.Vector3(...CONFIG.sun.direction) },
      mode: { value: probe === 'f' ? 1 : (probe === 'color' ? 2 : 0) },
    },
    vertexShader: `
      in vec3 position;
      in vec2 uv;
      out vec2 vUv;
      void main() { vUv = uv; gl_Position = vec4(position.xy, 0.0, 1.0); }`,
    fragmentShader: `
      precision highp float;
      uniform sampler2D sceneColor;
      uniform sampler2D sceneDepth;
      uniform mat4 projectionInverse;
      uniform mat3 cameraRotation;
      uniform vec3 eye;
      uniform float time;
      uniform vec3 sunDir;
      uniform int mode;
      in vec2 vUv;
      out vec4 outColor;
      ${fogSource}
      const float SKY_DISTANCE = ${CONFIG.sky_distance.toFixed(6)};
      const float MIN_TRANSMITTANCE = ${CONFIG.min_transmittance.toFixed(6)};
      vec3 to_srgb(vec3 c) {
        c = clamp(c, 0.0, 1.0);
        return mix(12.92 * c, 1.055 * pow(c, vec3(1.0 / 2.4)) - 0.055, step(vec3(0.0031308), c));
      }
      void main() {
        float d = texture(sceneDepth, vUv).r;
        vec4 view = projectionInverse * vec4(vUv * 2.0 - 1.0, d * 2.0 - 1.0, 1.0);
        vec3 ray = cameraRotation * (view.xyz / view.w);       // world offset from the eye (eye: local frame)
        vec3 dir = normalize(ray);
        bool hit = d < 1.0;
        bool sky_far = !hit && SKY_DISTANCE < 0.0;
        vec3 p = eye + (hit ? ray : SKY_DISTANCE * dir);
        vec3 color = texture(sceneColor, vUv).rgb;
        vec3 fogged = {{prefix}}apply(color, eye, p, time, sunDir);
        float f = sky_far ? MIN_TRANSMITTANCE : {{prefix}}transmittance(eye, p, time);
        fogged = sky_far ? mix({{prefix}}color_at(dir, sunDir, time), color, MIN_TRANSMITTANCE) : fogged;
        outColor = mode == 1 ? vec4(f, d, 0.0, 1.0) : vec4(to_srgb(fogged), 1.0);   // 2: colour, in a float target
      }`,
    depthTest: false, depthWrite: false,
  });
  const quad = new THREE.Mesh(new THREE.PlaneGeometry(2, 2), material);
  quad.frustumCulled = false;
  const quadScene = new THREE.Scene();
  quadScene.add(quad);
  const quadCamera = new THREE.OrthographicCamera(-1, 1, 1, -1, 0, 1);

  function draw(t) {
    camera.updateMatrixWorld();
    material.uniforms.projectionInverse.value.copy(camera.projectionMatrixInverse);
    material.uniforms.cameraRotation.value.setFromMatrix4(camera.matrixWorld);
    material.uniforms.eye.value.copy(camera.position).sub(fogOrigin);     // float64, then uploaded
    material.uniforms.time.value = t;
    renderer.setRenderTarget(sceneTarget);
    renderer.render(scene, camera);
    renderer.setRenderTarget(null);
    renderer.render(quadScene, quadCamera);
  }

  if (probe === 'f' || probe === 'color') {
    const channels = probe === 'f' ? 1 : 3;
    const out = new THREE.WebGLRenderTarget(W, H, { type: THREE.FloatType });
    draw(heldTime ?? 0);
    renderer.setRenderTarget(out);
    renderer.render(quadScene, quadCamera);
    const pixels = new Float32Array(W * H * 4);
    renderer.readRenderTargetPixels(out, 0, 0, W, H, pixels);
    const f = new Float32Array(W * H * channels);
    for (let y = 0; y < H; y++) for (let x = 0; x < W; x++) for (let c = 0; c < channels; c++)
      f[(y * W + x) * channels + c] = pixels[((H - 1 - y) * W + x) * 4 + c];
    const bytes = new Uint8Array(f.buffer);
    let text = '';
    for (let i = 0; i < bytes.length; i++) text += String.fromCharCode(bytes[i]);
    document.getElementById('fog-probe').textContent = `${W} ${H} ${channels} ${btoa(text)}`;
    status.textContent = 'probe written';
    return;
  }

  const clock = new THREE.Clock();
  const { duration, loop } = CONFIG;
  let playing = heldTime === null;
  let t = heldTime ?? startTime;
  const button = document.getElementById('play');
  const play = (on) => { playing = on; button.textContent = playing ? 'pause' : 'play'; };
  play(playing);
  button.onclick = () => {
    if (!playing && duration !== null && !loop && t >= duration) t = 0;    // at the end: again from 0 s
    play(!playing);
  };
  status.textContent = CONFIG.design;
  const readout = document.getElementById('time');
  // Applied to the start time too, before the first frame.
  function advance(dt) {
    if (!playing) return;
    t += dt;
    if (duration !== null && !loop && t >= duration) { t = duration; play(false); }
  }
  advance(0);
  readout.textContent = `t = ${t.toFixed(1)} s`;
  renderer.setAnimationLoop(() => {
    advance(fixedStep ?? clock.getDelta());
    readout.textContent = `t = ${t.toFixed(1)} s`;
    controls.update();
    draw(t);
  });
}
