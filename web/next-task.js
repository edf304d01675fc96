// @ts-check
// The next task, through a message port: a timer's would wait 4 ms once five are nested (the
// HTML standard's clamping), which the hundreds of steps of a class's grading add up. The
// teacher view's worker and its helpers yield with it.

const channel = new MessageChannel();
/** @type {(() => void)[]} */
const queued = [];
channel.port1.onmessage = () => queued.shift()?.();

/** Resolves in a task of its own, after those already queued. @returns {Promise<void>} */
export function nextTask() {
  return new Promise((resolve) => {
    queued.push(() => resolve());
    channel.port2.postMessage(0);
  });
}
