// What the inspector's panels share: the page's elements by id, and one colour per strategy so
// that a strategy looks the same in the belief bars, their history and the map's predicted poses.

export const $ = <T extends HTMLElement>(id: string) => document.getElementById(id) as T;

// A colour per strategy, in the belief's order (distinct on the dark background).
const PALETTE = ["#3cc0ff", "#f0a030", "#38d070", "#e36bd8", "#ffd84a", "#8f7dff", "#ff7b6b", "#5fe0c8", "#c0c0c0"];
export const colourOf = (i: number) => PALETTE[i % PALETTE.length];
