// Exports: the formats the run panel links to and the names a run's files are saved as.

/** The formats the run panel links to, as `graspga export --format` names them. */
export const EXPORT_FORMATS = [
  { format: 'json', label: 'JSON', extension: 'json' },
  { format: 'csv', label: 'CSV', extension: 'csv' },
  { format: 'ply', label: 'PLY', extension: 'ply' },
  { format: 'yaml', label: 'YAML', extension: 'yaml' },
  { format: 'mcap', label: 'MCAP', extension: 'mcap' },
];

/** The MCAP page drawing a run's MCAP export, as Foxglove would. */
export const mcapViewUrl = (runId) => `mcap.html?src=${encodeURIComponent(`/api/runs/${runId}/export?format=mcap`)}`;

/** "graspga-run-3.png": the name a run's screenshot or export is saved as. */
export const exportFileName = (runId, extension) => `graspga-run-${runId}.${extension}`;
