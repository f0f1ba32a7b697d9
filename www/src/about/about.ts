// The About view: a walk through each panel for a student, with the equations of each block
// (cloned from the build-time MathML templates into the slots of index.html).
import { equation } from '../shared/equations';

export function fillAbout(version: string): void {
  for (const slot of document.querySelectorAll<HTMLElement>('[data-eq-slot]')) {
    if (slot.childElementCount > 0) continue;
    const eq = equation(slot.dataset.eqSlot ?? '');
    if (eq) slot.append(eq);
  }
  const v = document.getElementById('about-version');
  if (v) v.textContent = `Core version ${version}.`;
}
