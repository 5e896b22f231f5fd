/**
 * The offscreen target the main pass draws into when the depth convention needs a
 * depth buffer the canvas does not have (32-bit float for reversed-Z). Colour is
 * RGBA8 holding sRGB-encoded values exactly as the canvas would, so presenting is a
 * plain blit and `device.readPixels()` afterwards reads the same bytes.
 */
import type { GLDevice } from '../gl/device.js';
import { RenderTarget, type DepthFormat } from '../gl/framebuffer.js';

/** A device-sized colour + depth target, remade after resize and context restore. */
export class FrameTarget {
  private target: RenderTarget | null = null;

  constructor(private readonly device: GLDevice, private readonly depthFormat: DepthFormat) {}

  /**
   * Whether the canvas can receive a blit: a multisampled default framebuffer cannot
   * (WebGL2 forbids blitting into one), and then the main pass draws into it directly.
   */
  canPresent(): boolean {
    const { gl } = this.device;
    gl.bindFramebuffer(gl.FRAMEBUFFER, null);
    return Number(gl.getParameter(gl.SAMPLES)) === 0;
  }

  /** Binds the target for drawing, making it first if it is missing or stale. */
  bind(): RenderTarget {
    const { device } = this;
    const { width, height } = device;
    if (!this.target?.alive || this.target.width !== width || this.target.height !== height) {
      this.target?.dispose();
      this.target = new RenderTarget(device, {
        width, height, color: ['rgba8'], depth: { format: this.depthFormat }, label: 'frame',
      });
    }
    device.gl.bindFramebuffer(device.gl.FRAMEBUFFER, this.target.handle);
    return this.target;
  }

  /** Copies the colour to the canvas and leaves the canvas bound, so reads see the frame. */
  present(): void {
    const { device } = this;
    const { gl } = device;
    const target = this.target;
    if (!target) return;
    // Blits honour the scissor test; the frame is copied whole.
    device.state.push({ scissor: { enabled: false } });
    try {
      gl.bindFramebuffer(gl.READ_FRAMEBUFFER, target.handle);
      gl.bindFramebuffer(gl.DRAW_FRAMEBUFFER, null);
      gl.blitFramebuffer(0, 0, target.width, target.height, 0, 0, target.width, target.height, gl.COLOR_BUFFER_BIT, gl.NEAREST);
    } finally {
      device.state.pop();
    }
    gl.bindFramebuffer(gl.FRAMEBUFFER, null);
  }

  /** Frees the target. */
  dispose(): void {
    this.target?.dispose();
    this.target = null;
  }
}
