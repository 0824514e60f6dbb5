// Exports: the formats the run panel links to and the names a run's files are saved as.

/** The formats the run panel links to, as `graspga export --format` names them. */
export const EXPORT_FORMATS = [
  { format: 'json', label: 'JSON', extension: 'json' },
  { format: 'csv', label: 'CSV', extension: 'csv' },
  { format: 'ply', label: 'PLY', extension: 'ply' },
];

/** "graspga-run-3.png": the name a run's screenshot or export is saved as. */
export const exportFileName = (runId, extension) => `graspga-run-${runId}.${extension}`;
