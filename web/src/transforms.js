// Pure data transforms: API JSON (graspga.run/1 records, run rows, points) -> what the scene,
// the charts and the lists draw. No DOM and no three.js here, so node --test covers it all.
// They live in transforms/, one module per thing transformed; this index is what the page
// modules and the tests import (as `T`).

export { AXIS_COLORS, CONTACT_COLORS, contactColor } from './transforms/colors.js';
export { compareCandidates, filterRuns, runSummary } from './transforms/run-rows.js';
export { formatDate, formatEpsilon, formatMeasures, significant } from './transforms/format.js';
export { formatHash, parseHash } from './transforms/url-hash.js';
export {
  boundingSphere, pickThreshold, pointArrays, pointInfo, pointSize, pointText, surfaceArrays,
} from './transforms/geometry.js';
export {
  coneEdges, frictionCoefficient, frictionCone, SMOOTH_CONE_SEGMENTS, tangentBasis,
} from './transforms/cones.js';
export { bestGraspWith, graspOfGeneration, graspOfRank, poseAxes } from './transforms/grasps.js';
export { camerasLinked, frameText, handText, withGeneration, withRunRow } from './transforms/records.js';
export { chartSeries, niceTicks } from './transforms/charts.js';
export {
  fileExtension, uploadedText, uploadLabel, uploadProblem, withUploads,
} from './transforms/uploads.js';
export { domainView } from './transforms/domain-view.js';
export { EXPORT_FORMATS, exportFileName, mcapViewUrl } from './transforms/export-files.js';
export {
  fieldBounds, fieldError, fieldLabel, formFields, parseTuples, rangeText, startParameters, tuplesText,
} from './transforms/start-form.js';
