// @ts-check
// The worker's whole-IMU calls (tab 5), loaded by worker.js with the module's second build,
// which has them. The session is the file in `slot`, with the gyroscope's own table in
// `gyroSlot` when there is one.
//
//   {id, op: 'fitImu', slot, gyroSlot, request: Partial<GyroRequest>, rate}
//        → {result: GyroOutcome (calib fit gyro --json), noise: ImuNoise | null, noiseError,
//           series: ImuSeries}: the noise of the initial still period; its error does not stop the fit.
//   {id, op: 'simulateImu', seed} → {bytes: ArrayBuffer (transferred), truth: ImuTruth}

/** Records of each sensor the time-series figure gets. */
const SERIES_POINTS = 1500;

/**
 * @param {typeof import('./pkg/imucal_wasm_logs.js')} lab
 * @param {{slot: string, gyroSlot: string | null, request: object, rate?: number}} msg
 * @param {(slot: string) => Uint8Array} bytesOf
 * @param {(e: unknown) => object} errorOf
 */
export function fitImu(lab, msg, bytesOf, errorOf) {
  const acc = bytesOf(msg.slot);
  const gyro = msg.gyroSlot ? bytesOf(msg.gyroSlot) : undefined;
  const result = lab.fitImu(acc, gyro, msg.request, msg.rate);
  let noise = null;
  let noiseError = null;
  try {
    noise = lab.imuNoise(acc, gyro, msg.request, msg.rate);
  } catch (e) {
    noiseError = errorOf(e);
  }
  return { result, noise, noiseError, series: lab.imuSeries(acc, gyro, SERIES_POINTS) };
}

/**
 * @param {typeof import('./pkg/imucal_wasm_logs.js')} lab
 * @param {{seed: number}} msg
 */
export function simulateImu(lab, msg) {
  const s = lab.simulateImu(msg.seed);
  return { bytes: s.bytes.slice().buffer, truth: s.truth };
}
