// The viewer is served from any folder (vocalip view, an installed share/ dir, a file server): relative paths.
import { defineConfig } from 'vite';

export default defineConfig({
  base: './',
  build: { outDir: 'dist', emptyOutDir: true, chunkSizeWarningLimit: 2000 },
});
