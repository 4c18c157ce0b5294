// A result rendered by hdrtone at view time (--bake): an RGB8 texture of the file's code values,
// shown as it is (the page draws it with exposure 0 and no encoding).
vec3 tone(vec3 c) { return c; }
