// The start form, built from GET /api/schema: its controls, checking what is typed, and the
// POST /api/runs body.
//
// The schema is {objects: [name, ...], fields: [{name, type, default, min, max, min_open,
// max_open, choices, unit, help, arity, max_items, syntax, ...}, ...]}: exactly what POST
// /api/runs takes besides the object. Nothing here names a field, so a new row in the server's
// table is a new control. Types: choice, integer, real, text (a string of at most max_items
// characters) and tuples (a list of tuples of `arity` numbers, at most max_items of them; typed
// as the flag text `syntax`, tuples separated by ';').

import { uploadLabel } from './uploads.js';

const NUMBER_TEXT = /^[+-]?(\d+\.?\d*|\.\d+)(e[+-]?\d+)?$/i;

/** The pseudo-field for the required `object`: one of the schema's built-in objects, or of the
 * uploaded ones T.withUploads added (`labels` name them for the select). */
function objectField(schema) {
  const uploaded = schema.uploaded ?? [];
  return { name: 'object', type: 'choice', choices: [...schema.objects, ...uploaded.map((entry) => entry.object)],
    labels: [...schema.objects, ...uploaded.map(uploadLabel)], default: schema.objects[0] ?? '', unit: '',
    help: uploaded.length ? 'the object to plan on: built in, or a file uploaded here'
      : 'the built-in object to plan on', required: true };
}

function checkSchema(schema) {
  if (!schema || !Array.isArray(schema.objects) || !Array.isArray(schema.fields)) {
    throw new Error('schema: expected {"objects": [...], "fields": [...]}');
  }
  for (const field of schema.fields) {
    if (typeof field?.name !== 'string' || field.name === '') throw new Error('schema: a field has no name');
    if (field.type === 'choice' && !Array.isArray(field.choices)) {
      throw new Error(`schema: ${field.name} has no choices`);
    }
    if (field.type === 'tuples' && !(Number.isInteger(field.arity) && field.arity > 0)) {
      throw new Error(`schema: ${field.name} has no arity`);
    }
  }
}

/** object, then every schema field, in the schema's order. */
function parameterFields(schema) {
  checkSchema(schema);
  return [objectField(schema), ...schema.fields];
}

/** A field's bounds as JS numbers: a missing one is -Infinity / Infinity. Integer bounds are
 * clamped to +-Number.MAX_SAFE_INTEGER: JSON.parse rounds larger ones (the seed's maximum
 * 2^63 - 1 arrives as 9223372036854775808, which the server would reject), and integers beyond
 * it are not exact as JS numbers anyway. */
export function fieldBounds(field) {
  const bound = (value, none) => {
    if (typeof value !== 'number' || Number.isNaN(value)) return none;
    if (field.type !== 'integer') return value;
    return Math.min(Math.max(value, -Number.MAX_SAFE_INTEGER), Number.MAX_SAFE_INTEGER);
  };
  return { min: bound(field.min, -Infinity), max: bound(field.max, Infinity),
    minOpen: field.min_open === true, maxOpen: field.max_open === true };
}

/** "[2, 1000000]", "(0, 90)", "ga, random or explore" (the server's wording). */
export function rangeText(field) {
  if (field.type === 'choice') {
    const choices = field.choices ?? [];
    return choices.length < 2 ? choices.join('')
      : `${choices.slice(0, -1).join(', ')} or ${choices.at(-1)}`;
  }
  const { min, max, minOpen, maxOpen } = fieldBounds(field);
  const number = (value) => (Number.isFinite(value) ? String(value) : value < 0 ? '-∞' : '∞');
  return `${minOpen || min === -Infinity ? '(' : '['}${number(min)}, ${number(max)}` +
    `${maxOpen || max === Infinity ? ')' : ']'}`;
}

/** "at most 64 tuples", "at most 1 tuple", "any number of tuples". */
function tupleCountText(field) {
  const most = field.max_items;
  return Number.isInteger(most) && most > 0 ? `at most ${most} tuple${most === 1 ? '' : 's'}`
    : 'any number of tuples';
}

/** The syntax of one tuple: the schema's, else "X1,...,Xn". */
const tupleSyntax = (field) => field.syntax ||
  Array.from({ length: field.arity }, (_, k) => `X${k + 1}`).join(',');

/** What a field takes, for messages: "an integer in [2, 1000000]", "a number in (0, 90) deg". */
function expectedText(field) {
  const unit = field.unit ? ` ${field.unit}` : '';
  if (field.type === 'choice') return `one of ${rangeText(field)}`;
  if (field.type === 'integer') return `an integer in ${rangeText(field)}${unit}`;
  if (field.type === 'real') return `a number in ${rangeText(field)}${unit}`;
  if (field.type === 'text') {
    return Number.isInteger(field.max_items) && field.max_items > 0
      ? `1 to ${field.max_items} characters` : 'some text';
  }
  if (field.type === 'tuples') {
    return `tuples ${tupleSyntax(field)} separated by ';' (${tupleCountText(field)}; empty: none)`;
  }
  return `a ${field.type ?? 'value'}`;
}

/** A tuples value as the form shows it: "0,0,-1,0.1;1,0,0,0.5" ('' for none). */
export function tuplesText(tuples) {
  return Array.isArray(tuples) ? tuples.map((tuple) => tuple.join(',')).join(';') : '';
}

/** Form text -> {value: [[numbers], ...]} or {error} for a tuples field: tuples separated by
 * ';', numbers by ',' (spaces anywhere); empty text is no tuple. */
export function parseTuples(field, text) {
  const parts = String(text ?? '').split(';').map((part) => part.trim()).filter(Boolean);
  const syntax = tupleSyntax(field);
  const value = [];
  for (const [k, part] of parts.entries()) {
    const cells = part.split(',').map((cell) => cell.trim());
    const where = parts.length > 1 ? `tuple ${k + 1} ('${part}')` : `'${part}'`;
    if (cells.length !== field.arity) {
      return { error: `${field.name}: ${where} has ${cells.length} number${cells.length === 1 ? '' : 's'}, ` +
        `expected ${field.arity} (${syntax}); separate tuples with ';'` };
    }
    const bad = cells.find((cell) => !NUMBER_TEXT.test(cell) || !Number.isFinite(Number(cell)));
    if (bad !== undefined) {
      return { error: `${field.name}: ${where}: '${bad}' is not a number (expected ${syntax})` };
    }
    value.push(cells.map(Number));
  }
  if (Number.isInteger(field.max_items) && field.max_items > 0 && value.length > field.max_items) {
    return { error: `${field.name}: ${value.length} tuples given, ${tupleCountText(field)}` };
  }
  return { value };
}

/** A readable label from a field's name: "friction_half_angle_deg" with unit "deg" ->
 * "Friction half angle (deg)", "time_limit_s" -> "Time limit (s)", "top_k" -> "Top k". */
export function fieldLabel(name, unit = '') {
  let words = String(name).split(/[_\s]+/).filter(Boolean);
  if (unit && words.length > 1 && words.at(-1) === unit) words = words.slice(0, -1);
  const text = words.join(' ');
  const label = text.charAt(0).toUpperCase() + text.slice(1);
  return unit ? `${label} (${unit})` : label;
}

/** The start form's controls from /api/schema: the object, then one per field, in order.
 * kind is 'select' (options: the values, labels: what the select shows for each), 'number' (step '1' or 'any', min / max for the input,
 * null when unbounded), 'text' (a text field, maxLength its max_items, or a type this page does
 * not know: sent as typed) or 'tuples' (a text input of tuples separated by ';', placeholder the
 * tuple syntax); `default` is the control's initial value as text; `title` is help, range, unit
 * and default.
 * @throws Error for a schema without objects or fields. */
export function formFields(schema) {
  return parameterFields(schema).map((field) => {
    const initial = field.type === 'tuples' ? tuplesText(field.default)
      : field.default === null || field.default === undefined ? '' : String(field.default);
    const defaultText = field.required || initial === '' ? ''
      : `; default ${initial}${field.unit ? ` ${field.unit}` : ''}`;
    const control = {
      name: field.name,
      label: fieldLabel(field.name, field.unit),
      kind: 'text',
      options: null,
      step: null,
      min: null,
      max: null,
      default: initial,
      title: [field.help, expectedText(field) + defaultText].filter(Boolean).join('\n'),
    };
    if (field.type === 'choice') {
      Object.assign(control, { kind: 'select', options: [...field.choices],
        labels: (field.labels ?? field.choices).map(String) });
    } else if (field.type === 'integer' || field.type === 'real') {
      const { min, max } = fieldBounds(field);
      Object.assign(control, { kind: 'number', step: field.type === 'integer' ? '1' : 'any',
        min: Number.isFinite(min) ? min : null, max: Number.isFinite(max) ? max : null });
    } else if (field.type === 'text' && Number.isInteger(field.max_items) && field.max_items > 0) {
      control.maxLength = field.max_items;
    } else if (field.type === 'tuples') {
      const syntax = tupleSyntax(field);
      Object.assign(control, { kind: 'tuples',
        placeholder: field.max_items === 1 ? syntax : `${syntax}; ${syntax}; …` });
    }
    return control;
  });
}

/** One form string as the field's value ({value}), or {error} if the field does not take it. */
function fieldValue(field, text) {
  const refused = { error: `${field.name}: expected ${expectedText(field)}` };
  if (field.type === 'tuples') return parseTuples(field, text);
  if (field.type === 'text') {
    const most = Number.isInteger(field.max_items) && field.max_items > 0 ? field.max_items : Infinity;
    return text !== '' && text.length <= most ? { value: text } : refused;
  }
  if (field.type === 'choice') {
    const lower = text.toLowerCase();
    return field.choices.some((choice) => String(choice).toLowerCase() === lower) ? { value: text } : refused;
  }
  if (field.type !== 'integer' && field.type !== 'real') return { value: text };
  if (!NUMBER_TEXT.test(text)) return refused;
  const value = Number(text);
  if (!Number.isFinite(value) || (field.type === 'integer' && !Number.isSafeInteger(value))) return refused;
  const { min, max, minOpen, maxOpen } = fieldBounds(field);
  const inside = (minOpen ? value > min : value >= min) && (maxOpen ? value < max : value <= max);
  return inside ? { value } : refused;
}

/** Whether a field's form text is good: null, or the message startParameters would give. */
export function fieldError(name, text, schema) {
  const field = parameterFields(schema).find((entry) => entry.name === name);
  if (!field) return null;
  const trimmed = String(text ?? '').trim();
  if (!KNOWN_TYPES.includes(field.type) && trimmed === '') return null;
  return fieldValue(field, trimmed).error ?? null;
}

/** The types this page checks; a field of another type is sent as typed (empty: left out). */
const KNOWN_TYPES = ['choice', 'integer', 'real', 'text', 'tuples'];

/** Form values (strings by field name) -> the POST /api/runs body, or {error, field} for the
 * first bad one (in schema order). Numbers become numbers, choices stay as given (the server
 * matches them ignoring case), tuples become lists of lists of numbers ([] for empty text). A
 * field missing from `values` (undefined) is left out, so the server's default applies, except
 * the object; an empty string is an error for objects, choices, numbers and text. Names that
 * are not in the schema are not sent. */
export function startParameters(values, schema) {
  const body = {};
  for (const field of parameterFields(schema)) {
    const raw = values?.[field.name];
    if ((raw === undefined || raw === null) && !field.required) continue;
    const text = String(raw ?? '').trim();
    if (!KNOWN_TYPES.includes(field.type) && text === '') continue;
    const { value, error } = fieldValue(field, text);
    if (error) return { error, field: field.name };
    body[field.name] = value;
  }
  return { body };
}
