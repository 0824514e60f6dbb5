// The colors the lists, the 3D view and its legend agree on: a grasp's contacts and a pose's axes.

/** Contact colors, in the order of a grasp's contacts (3 to 5 of them: hand.fingers); the
 * lists and the 3D view agree. */
export const CONTACT_COLORS = ['#ff6b6b', '#ffd166', '#3ddc97', '#4cc9f0', '#c77dff'];

/** The color of contact i. */
export const contactColor = (i) => CONTACT_COLORS[i % CONTACT_COLORS.length];

/** The colors of a pose's x, y and z axes (RGB, as every robotics viewer draws frames). */
export const AXIS_COLORS = ['#ff3b30', '#34c759', '#0a84ff'];
