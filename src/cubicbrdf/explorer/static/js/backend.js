// The renderer switch: WebGL 2 (WebGLRenderer with the GLSL patch, views.js) or WebGPU (WebGPURenderer with
// the TSL/WGSL module, views_webgpu.js). The control appears only where the browser offers both (a WebGPU
// adapter: a secure context such as 127.0.0.1, and a browser with WebGPU); WebGL 2 stays the default.

import { Views } from './views.js';

async function webgpuAdapter() {
  if (!('gpu' in navigator)) return false;
  try {
    return (await navigator.gpu.requestAdapter()) !== null;
  } catch {
    return false;
  }
}

// stop the old views: their orbit controls, their renderer and their redraws
function release(old) {
  for (const v of old.views || []) v.controls.dispose();
  old.views = [];
  old.request = () => {};
  old.renderer?.dispose();
}

// a canvas keeps its first context type: switching renderers needs a fresh one in its place
function freshCanvas(old) {
  const canvas = old.cloneNode(false);
  old.replaceWith(canvas);
  return canvas;
}

/**
 * Add the renderer control to `container` when WebGPU is offered (resolves to whether it was added).
 *
 * @param {HTMLElement} container where the control goes (the page's controls)
 * @param {object} setup {canvas: () => the views' canvas, views: () => the current views, patch (WebGL),
 *   callbacks (as for Views), onSwitch(views, backend): the page takes the new views}
 */
export async function mountRendererSwitch(container, { canvas, views, patch, callbacks, onSwitch }) {
  if (!(await webgpuAdapter())) return false;
  const control = document.createElement('div');
  control.className = 'control';
  control.innerHTML = `<label for="renderer">Renderer</label>
    <select id="renderer">
      <option value="webgl">WebGL 2 (WebGLRenderer, GLSL patch)</option>
      <option value="webgpu">WebGPU (WebGPURenderer, TSL / WGSL)</option>
    </select>
    <p class="help" id="renderer-problem" hidden></p>`;
  container.insertBefore(control, container.querySelector('.help') || null);
  const select = control.querySelector('select');
  const problem = control.querySelector('#renderer-problem');
  let webgpuPatch = null;
  select.addEventListener('change', async () => {
    select.disabled = true;
    problem.hidden = true;
    const old = views();
    try {
      release(old);
      const target = freshCanvas(canvas());
      let next;
      if (select.value === 'webgpu') {
        webgpuPatch ??= await import('../generated/three-webgpu.js');
        const { ViewsWebGPU } = await import('./views_webgpu.js');
        next = await ViewsWebGPU.create(target, webgpuPatch, callbacks);
      } else {
        next = new Views(target, patch, callbacks);
      }
      // one camera for both (the orbit stays, and the light drag reads the camera it was set up with)
      next.camera = old.camera;
      onSwitch(next, select.value);
    } catch (error) {
      problem.textContent = `Could not switch to ${select.value}: ${error.message}`;
      problem.hidden = false;
    } finally {
      select.disabled = false;
    }
  });
  return true;
}
