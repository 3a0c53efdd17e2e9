// The five weight curves under the face, the phone labels above them and a playhead (canvas 2D). The curves
// are drawn once into an offscreen canvas; each frame copies it and draws the playhead.
import { VOWELS } from './animation.js';

export const COLORS = { a: '#ff6b6b', i: '#ffd166', u: '#06d6a0', e: '#4cc9f0', o: '#b388ff' };
const LABELS_HEIGHT = 22;
const LEGEND_WIDTH = 28;

export class WeightPlot {
  constructor(canvas) {
    this.canvas = canvas;
    this.background = document.createElement('canvas');
    this.background.width = canvas.width;
    this.background.height = canvas.height;
    this.animation = null;
  }

  x(t) {
    return LEGEND_WIDTH + (t / this.animation.duration) * (this.canvas.width - LEGEND_WIDTH - 4);
  }

  time(x) {
    return ((x - LEGEND_WIDTH) / (this.canvas.width - LEGEND_WIDTH - 4)) * this.animation.duration;
  }

  setAnimation(animation) {
    this.animation = animation;
    const g = this.background.getContext('2d');
    const { width, height } = this.background;
    const top = LABELS_HEIGHT + 4, bottom = height - 6;
    g.fillStyle = '#2b2f38';
    g.fillRect(0, 0, width, height);
    g.font = '11px system-ui, sans-serif';
    g.textAlign = 'center';
    g.textBaseline = 'middle';
    for (const p of animation.phonemes) {
      const x0 = this.x(p.start), x1 = this.x(p.end);
      g.fillStyle = p.group === 'sil' ? '#262a31' : '#353b47';
      g.fillRect(x0, 0, x1 - x0, LABELS_HEIGHT);
      g.fillStyle = '#4a5160';
      g.fillRect(x0, 0, 1, height);
      g.fillStyle = '#dfe3ea';
      if (x1 - x0 >= g.measureText(p.phone).width + 2) g.fillText(p.phone, (x0 + x1) / 2, LABELS_HEIGHT / 2);
    }
    const steps = Math.max(2, Math.ceil(this.x(animation.duration) - LEGEND_WIDTH));
    VOWELS.forEach((v, n) => {
      g.strokeStyle = COLORS[v];
      g.lineWidth = 1.5;
      g.beginPath();
      for (let s = 0; s <= steps; s++) {
        const t = (s / steps) * animation.duration;
        const y = bottom - animation.weightsAt(t)[v] * (bottom - top);
        s === 0 ? g.moveTo(this.x(t), y) : g.lineTo(this.x(t), y);
      }
      g.stroke();
      g.fillStyle = COLORS[v];
      g.textAlign = 'left';
      g.fillText(v, 6, top + 10 + n * 16);
    });
    this.draw(0);
  }

  draw(t) {
    const g = this.canvas.getContext('2d');
    g.drawImage(this.background, 0, 0);
    if (!this.animation) return;
    const x = this.x(Math.min(t, this.animation.duration));
    g.fillStyle = '#ffffff';
    g.fillRect(x - 1, 0, 2, this.canvas.height);
  }
}
