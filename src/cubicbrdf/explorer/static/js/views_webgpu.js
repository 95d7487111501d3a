// The live views on WebGPU: views.js's scene, views and difference views, drawn by three.js's
// WebGPURenderer with MeshPhongNodeMaterial, stock and given each model by the generated WebGPU module
// (generated/three-webgpu.js: TSL functions over the package's WGSL export, the lighting model's direct()
// with pow(N.H, n) replaced). Everything else (scene, camera, light, orbit and light drag, the scissored
// viewport per view element on one canvas) is views.js's own code, inherited.

import * as THREE from 'three/webgpu';
import { colorSpaceToWorking, dot, float, min, select, texture, uniform, uv, vec2, vec3, vec4 } from 'three/tsl';
import { Views } from './views.js';

export class ViewsWebGPU extends Views {
  // async: WebGPURenderer needs an adapter and a device before its first frame
  static async create(canvas, patch, callbacks) {
    const views = new ViewsWebGPU(canvas, patch, callbacks);
    await views.renderer.init();
    if (views.renderer.backend.isWebGPUBackend !== true) {
      views.dispose();
      throw new Error('this browser offers no WebGPU adapter');
    }
    views.ready = true;
    views.request();
    return views;
  }

  constructor(canvas, patch, callbacks) {
    // views.js's constructor makes a WebGLRenderer on the canvas it gets; a canvas keeps its first context
    // type, so it gets a detached one, whose renderer is released at once
    const holder = document.createElement('div');
    const scratch = document.createElement('canvas');
    holder.append(scratch);
    super(scratch, patch, callbacks);
    this.renderer.dispose();
    this.renderer.forceContextLoss();
    this.canvas = canvas;
    this.renderer = new THREE.WebGPURenderer({ canvas, antialias: false, alpha: true });
    this.renderer.setPixelRatio(Math.min(window.devicePixelRatio || 1, 2));
    this.renderer.toneMapping = THREE.NoToneMapping;
    this.renderer.setClearColor(0x000000, 0);
    // the difference view as nodes: (model - reference) luminance times the gain, orange brighter, blue darker;
    // views.js sets diffMaterial.uniforms.{tModel, tReference, gain}.value, which these nodes hold
    const gain = uniform(16);
    const at = vec2(uv().x, uv().y.oneMinus()); // a render target's rows run top down on WebGPU
    const model = texture(new THREE.Texture(), at);
    const reference = texture(new THREE.Texture(), at);
    const d = dot(model.rgb.sub(reference.rgb), vec3(0.2126, 0.7152, 0.0722)).mul(gain);
    const colour = select(d.greaterThanEqual(0.0), vec3(1.0, 0.55, 0.1).mul(d), vec3(0.15, 0.5, 1.0).mul(d.negate()));
    const diff = new THREE.NodeMaterial();
    // WebGPURenderer encodes the whole canvas to sRGB on output; views.js's ShaderMaterial writes its colour
    // as it is, so the colour is decoded first to look the same
    diff.fragmentNode = colorSpaceToWorking(vec4(min(colour, vec3(1.0)), float(1.0)), THREE.SRGBColorSpace);
    this.diffScene.children[0].material = diff;
    this.diffMaterial = { uniforms: { gain, tModel: model, tReference: reference } };
    // views.js places viewports from the canvas's bottom edge (WebGL); WebGPU's viewport origin is the top
    for (const name of ['setViewport', 'setScissor']) {
      const set = this.renderer[name].bind(this.renderer);
      this.renderer[name] = (x, y, width, height) => set(x, this.canvas.clientHeight - y - height, width, height);
    }
    this.backend = 'webgpu';
    new ResizeObserver(() => this.request()).observe(canvas.parentElement);
  }

  _material() {
    return new THREE.MeshPhongNodeMaterial({ color: new THREE.Color(0.10, 0.17, 0.32), specular: new THREE.Color(0.6, 0.6, 0.6), shininess: this.exponent || 25 });
  }

  materialFor(model) {
    if (!this.materials.has(model)) {
      const material = this._material();
      this.patch.patchPhongNodeMaterial(material, { model, exponent: this.exponent });
      this.materials.set(model, material);
    }
    return this.materials.get(model);
  }

  request() {
    if (this.ready) super.request();
  }

  _targets(width, height) {
    if (!this.targets || this.targets.width !== width || this.targets.height !== height) {
      this.targets?.model.dispose();
      this.targets?.reference.dispose();
      const make = () => new THREE.RenderTarget(width, height, { type: THREE.FloatType, depthBuffer: true });
      this.targets = { width, height, model: make(), reference: make() };
    }
    return this.targets;
  }

  dispose() {
    for (const v of this.views) v.controls.dispose();
    this.views = [];
    this.ready = false;
    this.renderer.dispose();
  }
}
