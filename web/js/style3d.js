// Colours and sizes of the structure's parts (no three.js import: safe to load anywhere).
export const GROUP_STYLE = {
  mast: { color: 0x2563eb, radius: 0.07, label: 'Mast' },
  antenna: { color: 0xd97706, radius: 0.055, label: 'Antenna' },
  cable: { color: 0x475569, radius: 0.03, label: 'Cable' },
  rigid: { color: 0x94a3b8, radius: 0.05, label: 'Rigid link' },
  structure: { color: 0x64748b, radius: 0.05, label: 'Structure' },
};

export function webglAvailable() {
  try {
    const c = document.createElement('canvas');
    return !!(c.getContext('webgl2') || c.getContext('webgl'));
  } catch {
    return false;
  }
}

