// Keyboard shortcuts for the common views (listed in the page's help line).

// Views along an axis: azimuth and elevation that look down it.
const along = { 1: [0, 0], 2: [90, 0], 3: [0, 90] };

export function bindKeys(viewer) {
  window.addEventListener('keydown', (e) => {
    if (e.ctrlKey || e.metaKey || e.altKey || e.target.closest?.('input, textarea, select')) return;
    const k = e.key;
    if (along[k]) viewer.setView(...along[k]);
    else if (k === '0' || k === 'r') viewer.resetView();
    else if (k === 'o') viewer.stage.toggleOrthographic();
    else if (k === '+' || k === '=') viewer.changeDepth(1);
    else if (k === '-') viewer.changeDepth(-1);
    else if (k === 'c') viewer.panel.toggleClip();
    else return;
    e.preventDefault();
  });
}

