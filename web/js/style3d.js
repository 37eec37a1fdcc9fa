// Colours and sizes of the structure's parts (no three.js import: safe to load anywhere).
export const GROUP_STYLE = {
  mast: { color: 0x2563eb, radius: 0.07, label: 'Mast' },
  antenna: { color: 0xd97706, radius: 0.055, label: 'Antenna' },
  cable: { color: 0x475569, radius: 0.03, label: 'Cable' },
  rigid: { color: 0x94a3b8, radius: 0.05, label: 'Rigid link' },
  structure: { color: 0x64748b, radius: 0.05, label: 'Structure' },
};

// Amplitude colour map (0 = dark blue ... 1 = yellow, viridis-like stops): where a mode moves.
export const AMP_STOPS = [[0, 0x440154], [0.25, 0x3b528b], [0.5, 0x21918c], [0.75, 0x5ec962], [1, 0xfde725]];
export const AMPLITUDE_GRADIENT = `linear-gradient(90deg, ${AMP_STOPS.map(([t, c]) => `#${c.toString(16).padStart(6, '0')} ${t * 100}%`).join(', ')})`;

export function webglAvailable() {
  try {
    const c = document.createElement('canvas');
    return !!(c.getContext('webgl2') || c.getContext('webgl'));
  } catch {
    return false;
  }
}

