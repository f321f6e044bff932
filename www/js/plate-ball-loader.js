// plate-ball-loader.js: load the playground from a classic script tag, and
// say why in every <plate-ball-playground> when the browser will not run it.
//
//   <script src="https://your.site/plateball/js/plate-ball-loader.js"></script>
//
// The element itself is an ES module (plate-ball-playground.js, next to this
// file). A browser does not run modules on a page opened from file://, nor a
// module from another site that does not send Access-Control-Allow-Origin
// (a sandboxed frame without allow-same-origin counts as another site): the
// element then never starts and so cannot explain itself. This file is a
// classic script, which runs in all those cases, so it can. See the README,
// "Hosting".
(function () {
  'use strict';
  var script = document.currentScript;
  var base = script && script.src ? script.src : location.href;
  var moduleUrl = new URL('plate-ball-playground.js', base).href;

  function whenParsed(fn) {
    if (document.readyState === 'loading') document.addEventListener('DOMContentLoaded', fn);
    else fn();
  }

  /** Write `text` into every instance that did not start (it has no shadow root). */
  function say(text) {
    var all = document.querySelectorAll('plate-ball-playground');
    for (var i = 0; i < all.length; i++) {
      var el = all[i];
      if (el.shadowRoot || el.querySelector('.plateball-problem')) continue;
      var p = document.createElement('p');
      p.className = 'plateball-problem';
      p.setAttribute('role', 'note');
      p.style.cssText =
        'margin:0 0 8px;padding:10px 14px;border-left:4px solid #c92a2a;border-radius:4px;' +
        'background:#fff5f5;color:#5c1a1a;font:14px/1.45 system-ui,sans-serif;';
      p.textContent = 'The interactive playground cannot start here. ' + text;
      el.insertBefore(p, el.firstChild);
    }
  }

  function reason() {
    if (self.origin === 'null') {
      return (
        'This page runs in a sandboxed frame without allow-same-origin, where the playground\u2019s module counts as ' +
        'coming from another site. Add allow-same-origin to the frame\u2019s sandbox, or embed the playground\u2019s ' +
        'own page (embed.html) in an iframe instead.'
      );
    }
    if (new URL(moduleUrl).origin !== location.origin) {
      return (
        'Its module, ' + moduleUrl + ', is on another site, which did not allow this page to use it: that site ' +
        'must send the header Access-Control-Allow-Origin (see the plateball README, Hosting).'
      );
    }
    return 'Its module, ' + moduleUrl + ', could not be loaded.';
  }

  if (location.protocol === 'file:') {
    whenParsed(function () {
      say(
        'This page was opened from a file (file://), and browsers run the playground\u2019s modules only on pages ' +
          'served over http(s). Serve the folder, for example with \u201cpython3 -m http.server\u201d, and open the ' +
          'page from http://localhost:8000/.'
      );
    });
    return;
  }
  var module = document.createElement('script');
  module.type = 'module';
  module.src = moduleUrl;
  module.onerror = function () {
    whenParsed(function () {
      say(reason());
    });
  };
  document.head.appendChild(module);
})();
