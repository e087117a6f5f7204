// What /api/schema sends (docs/dashboard-api.md, Steering), read as the contract states it and no
// other way: a type this page does not know is an error shown at its key, never a guess.

// config::KeyTypeName's words, every type a key of the experiment file has
export const KEY_TYPES = ['string', 'integer', 'number', 'boolean', 'string_list', 'weights', 'durations'];

// the top-level keys (name, seed, runs) are the section named ''
export const isTopLevel = (section) => section === '';

// "section.key", the name errors of the server give as `field`
export const fieldName = (section, key) => (isTopLevel(section) ? key : `${section}.${key}`);

// why this page cannot show key `k`, or null
export function schemaProblem(section, k) {
  if (KEY_TYPES.includes(k.type)) return null;
  return `the server sent the type ${JSON.stringify(k.type)} for ${fieldName(section, k.key)}, which this page does not know (${KEY_TYPES.join(', ')}): reload the page, or rebuild the front end with the server`;
}

// a default as its input shows it
export function defaultText(type, value) {
  if (type === 'string_list') return value.join(', ');
  if (type === 'boolean') return value ? 'true' : 'false';
  return String(value);
}
