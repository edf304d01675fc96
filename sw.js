// @ts-check
// The lab's service worker lives beside index.html so that it controls the page itself;
// the caching logic is in web/sw.js.
importScripts('web/sw.js');
