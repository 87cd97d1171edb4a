// Touch on the drawing. A tap adds a point; a finger put down on a point holds it: moving drags
// it, holding still deletes it; two fingers zoom and pan the view. A swipe that starts anywhere
// else is the browser's: it scrolls the page, so that a phone's whole screen of drawing does not
// trap the page under it (the drawing's touch-action lets the browser pan, and only the gestures
// above cancel their touches).

// A finger covers more than a mouse pointer: a point this close (CSS px) is under it.
const HIT_PX = 20;
// Moved this far, a touch is a drag or a swipe, not a tap or a hold.
const SLOP_PX = 8;
const HOLD_MS = 600;

/**
 * Listens to the touches on `element`. `actions` does the work, in client (CSS px) coordinates:
 * pointAt(x, y, radiusPx) → index or -1, add(x, y), startDrag(index), drag(index, x, y),
 * endDrag(index), remove(index), zoom(factor, x, y) about a place, pan(dx, dy).
 */
export function attachTouch(element, actions) {
  let gesture = null;

  const cancelHold = () => {
    if (gesture?.hold) clearTimeout(gesture.hold);
  };
  const pinchOf = (a, b) => ({
    kind: 'pinch',
    distance: Math.hypot(a.clientX - b.clientX, a.clientY - b.clientY),
    x: (a.clientX + b.clientX) / 2,
    y: (a.clientY + b.clientY) / 2,
  });

  element.addEventListener('touchstart', (event) => {
    if (event.touches.length >= 2) {
      event.preventDefault();
      cancelHold();
      if (gesture?.kind === 'drag' && gesture.moved) actions.endDrag(gesture.index);
      gesture = pinchOf(event.touches[0], event.touches[1]);
      return;
    }
    const t = event.changedTouches[0];
    const index = actions.pointAt(t.clientX, t.clientY, HIT_PX);
    const start = { id: t.identifier, x: t.clientX, y: t.clientY };
    if (index < 0) {
      gesture = { kind: 'tap', ...start };
      return;
    }
    // A point is held: this touch is not the page's to scroll.
    event.preventDefault();
    gesture = { kind: 'drag', ...start, index, moved: false };
    gesture.hold = setTimeout(() => {
      if (gesture?.kind !== 'drag' || gesture.moved) return;
      actions.remove(gesture.index);
      gesture = { kind: 'done' };
    }, HOLD_MS);
  }, { passive: false });

  element.addEventListener('touchmove', (event) => {
    if (!gesture) return;
    if (gesture.kind === 'pinch') {
      if (event.touches.length < 2) return;
      event.preventDefault();
      const next = pinchOf(event.touches[0], event.touches[1]);
      if (next.distance > 0 && gesture.distance > 0) actions.zoom(gesture.distance / next.distance, gesture.x, gesture.y);
      actions.pan(next.x - gesture.x, next.y - gesture.y);
      gesture = next;
      return;
    }
    const t = [...event.changedTouches].find((c) => c.identifier === gesture.id);
    if (!t) return;
    const far = Math.hypot(t.clientX - gesture.x, t.clientY - gesture.y) > SLOP_PX;
    if (gesture.kind === 'tap') {
      if (far) gesture = null;  // a swipe: the browser scrolls
      return;
    }
    if (gesture.kind !== 'drag') return;
    event.preventDefault();
    if (!gesture.moved && !far) return;
    if (!gesture.moved) {
      cancelHold();
      gesture.moved = true;
      actions.startDrag(gesture.index);
    }
    actions.drag(gesture.index, t.clientX, t.clientY);
  }, { passive: false });

  element.addEventListener('touchend', (event) => {
    if (!gesture) return;
    cancelHold();
    if (gesture.kind === 'pinch') {
      if (event.touches.length < 2) gesture = event.touches.length === 0 ? null : { kind: 'done' };
      event.preventDefault();
      return;
    }
    if (event.touches.length > 0) return;
    // No mouse events made up after the touch: they would add or delete a point a second time.
    if (event.cancelable) event.preventDefault();
    if (gesture.kind === 'tap') actions.add(gesture.x, gesture.y);
    else if (gesture.kind === 'drag' && gesture.moved) actions.endDrag(gesture.index);
    gesture = null;
  }, { passive: false });

  element.addEventListener('touchcancel', () => {
    cancelHold();
    if (gesture?.kind === 'drag' && gesture.moved) actions.endDrag(gesture.index);
    gesture = null;
  });
}
