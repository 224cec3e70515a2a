// The sound cues (cues.ts) as the style names them: style.json's "sounds" gives a file under
// assets/ per cue, bundled by Vite as URLs at build time. The player can be switched off (the
// play page's "Sound" box, remembered in localStorage).

import type { Cue } from "./cues";
import { style } from "./style";

// Every sound file in assets/sounds/, by its path relative to assets/ ("sounds/caught.wav").
const FILES = import.meta.glob("../../../assets/sounds/*.wav", { query: "?url", import: "default", eager: true }) as Record<
  string,
  string
>;

export function soundUrl(cue: Cue): string | undefined {
  return FILES[`../../../assets/${style().sounds[cue]}`];
}

const STORAGE_KEY = "cdp-sound";

export class SoundPlayer {
  private readonly audio = new Map<Cue, HTMLAudioElement>();
  enabled: boolean;

  // On unless the participant switched it off.
  constructor(private readonly storage: Storage | null) {
    this.enabled = storage?.getItem(STORAGE_KEY) !== "off";
  }

  setEnabled(on: boolean): void {
    this.enabled = on;
    this.storage?.setItem(STORAGE_KEY, on ? "on" : "off");
  }

  // True when a sound was started. A browser may refuse to play before the person has touched
  // the page (autoplay rules): that refusal is not an error of the game's.
  play(cue: Cue): boolean {
    if (!this.enabled) return false;
    const url = soundUrl(cue);
    if (!url) return false;
    let a = this.audio.get(cue);
    if (!a) {
      a = new Audio(url);
      this.audio.set(cue, a);
    }
    a.currentTime = 0;
    a.play().catch(() => undefined);
    return true;
  }
}
