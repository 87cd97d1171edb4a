#include "openapi.hpp"

namespace connect2d::server {
namespace {

// Kept by hand next to the route table in server.cpp; a test checks that both list the same
// operations.
constexpr const char* document = R"json(
{
  "openapi": "3.0.3",
  "info": {
    "title": "connect2d",
    "description": "Closed boundaries through unorganised 2D points (the Connect2D algorithm), and in curves mode open curves too. Every error is JSON: {\"error\": {\"code\", \"message\", \"details\"}}. Every path also answers OPTIONS (204 with Allow, and CORS preflight headers for allowed origins) and GET paths answer HEAD. GET / serves a web page for trying the service in a browser (with its scripts, such as /js/connect2d.js, the JavaScript client); those files are not part of this API and need no token.",
    "license": {"name": "see the repository"}
  },
  "paths": {
    "/v1/reconstruct": {
      "post": {
        "operationId": "reconstruct",
        "summary": "Reconstruct the boundary through a point set",
        "description": "The options travel in the body; format is the only query parameter, and any other (or one without a value) gets 400 invalid_parameter with the accepted names in details.accepted.",
        "security": [{"bearer": []}, {}],
        "parameters": [
          {"name": "format", "in": "query", "required": false,
           "description": "json (default) or geojson; without it, Accept: application/geo+json selects GeoJSON",
           "schema": {"type": "string", "enum": ["json", "geojson"]}},
          {"name": "Accept", "in": "header", "required": false, "schema": {"type": "string"},
           "description": "application/geo+json for a GeoJSON FeatureCollection"}
        ],
        "requestBody": {
          "required": true,
          "content": {"application/json": {"schema": {"$ref": "#/components/schemas/ReconstructRequest"}}}
        },
        "responses": {
          "200": {
            "description": "The curves through the points",
            "content": {
              "application/json": {"schema": {"$ref": "#/components/schemas/Result"}},
              "application/geo+json": {"schema": {"$ref": "#/components/schemas/FeatureCollection"}}
            }
          },
          "400": {"$ref": "#/components/responses/BadRequest"},
          "401": {"$ref": "#/components/responses/Unauthorized"},
          "405": {"$ref": "#/components/responses/MethodNotAllowed"},
          "411": {"$ref": "#/components/responses/LengthRequired"},
          "413": {"$ref": "#/components/responses/TooLarge"},
          "415": {"$ref": "#/components/responses/UnsupportedMediaType"},
          "422": {"$ref": "#/components/responses/Unprocessable"},
          "503": {"$ref": "#/components/responses/Unavailable"}
        }
      }
    },
    "/v1/reconstruct/image": {
      "post": {
        "operationId": "reconstructImage",
        "summary": "Reconstruct the shapes in an image",
        "description": "Samples the picture with connect2d::sampling, as `connect2d image` does (the query parameters are its flags, with underscores: --largest-only is largest_only; any other name, or a parameter without a value, is 400 invalid_parameter naming it, with the accepted names in details.accepted), and reconstructs the points (by default in components mode, one closed curve per object and one per hole, and for method=edges in curves mode, open and closed curves, so that an edge that does not close stays a stroke). silhouette: the foreground is the alpha channel when it varies, otherwise the pixels brighter than the threshold (darker with invert); its boundary is sampled every `spacing` px and refined to sub-pixel precision. edges: Canny edges, one point per grid cell. The format (PNG, JPEG, BMP, TIFF or WebP) is read from the bytes; the declared size is checked against --max-image-pixels from the file header before decoding. The answer is the JSON `connect2d image` prints. Coordinates are pixels, x right, y down, pixel centres at whole numbers.",
        "security": [{"bearer": []}, {}],
        "parameters": [
          {"name": "method", "in": "query", "required": false, "schema": {"type": "string", "enum": ["silhouette", "edges"], "default": "silhouette"}},
          {"name": "mode", "in": "query", "required": false, "description": "components: one closed curve per object and hole; single: one closed curve through all points; curves: open and closed curves, for strokes, scans and edge maps. Default components, curves for method=edges", "schema": {"type": "string", "enum": ["components", "single", "curves"]}},
          {"name": "threshold", "in": "query", "required": false, "description": "foreground level on the 0-255 scale; default Otsu's threshold on gray, 127.5 on alpha", "schema": {"type": "number", "minimum": 0, "maximum": 255}},
          {"name": "invert", "in": "query", "required": false, "description": "dark objects on a light background", "schema": {"type": "boolean", "default": false}},
          {"name": "largest_only", "in": "query", "required": false, "description": "keep only the largest object and its holes", "schema": {"type": "boolean", "default": false}},
          {"name": "spacing", "in": "query", "required": false, "description": "px between samples; default max(2, min(width, height) / 200), raised to stay within max_points", "schema": {"type": "number", "minimum": 1}},
          {"name": "max_points", "in": "query", "required": false, "description": "most points to sample (the spacing grows to fit); default 200000, at most the server's --max-points", "schema": {"type": "integer", "minimum": 3, "default": 200000}},
          {"name": "canny_low", "in": "query", "required": false, "description": "edges: lower Canny threshold; default half the upper one; at most canny_high", "schema": {"type": "number", "minimum": 0}},
          {"name": "canny_high", "in": "query", "required": false, "description": "edges: upper Canny threshold; default Otsu's threshold", "schema": {"type": "number", "exclusiveMinimum": 0}},
          {"name": "seed", "in": "query", "required": false, "description": "seed for the order of the points (and the jitter of edge points)", "schema": {"type": "integer", "minimum": 0, "maximum": 9223372036854775807}},
          {"name": "stages", "in": "query", "required": false, "description": "include the intermediate graphs of the reconstruction (BC0, B_e, inflated and sculptured boundaries) as \"stages\", edges indexing \"points\", as `connect2d image --stages`; ignored for GeoJSON", "schema": {"type": "boolean", "default": false}},
          {"name": "times", "in": "query", "required": false, "description": "include the times_ms members; false gives byte-identical answers for equal requests", "schema": {"type": "boolean", "default": true}},
          {"name": "format", "in": "query", "required": false,
           "description": "json (default) or geojson, as `connect2d image --format`; without it, Accept: application/geo+json selects GeoJSON, in pixel coordinates",
           "schema": {"type": "string", "enum": ["json", "geojson"]}},
          {"name": "Accept", "in": "header", "required": false, "schema": {"type": "string"},
           "description": "application/geo+json for a GeoJSON FeatureCollection"}
        ],
        "requestBody": {
          "required": true,
          "content": {
            "image/png": {"schema": {"type": "string", "format": "binary"}},
            "image/jpeg": {"schema": {"type": "string", "format": "binary"}},
            "image/bmp": {"schema": {"type": "string", "format": "binary"}},
            "image/tiff": {"schema": {"type": "string", "format": "binary"}},
            "image/webp": {"schema": {"type": "string", "format": "binary"}},
            "multipart/form-data": {
              "schema": {"type": "object", "required": ["image"], "properties": {"image": {"type": "string", "format": "binary"}}}
            }
          }
        },
        "responses": {
          "200": {"description": "The curves, the image size and the sampled points",
                  "content": {"application/json": {"schema": {"$ref": "#/components/schemas/ImageResult"}},
                              "application/geo+json": {"schema": {"$ref": "#/components/schemas/FeatureCollection"}}}},
          "400": {"$ref": "#/components/responses/BadRequest"},
          "401": {"$ref": "#/components/responses/Unauthorized"},
          "405": {"$ref": "#/components/responses/MethodNotAllowed"},
          "411": {"$ref": "#/components/responses/LengthRequired"},
          "413": {"$ref": "#/components/responses/TooLarge"},
          "415": {"$ref": "#/components/responses/UnsupportedMediaType"},
          "422": {"$ref": "#/components/responses/Unprocessable"},
          "503": {"$ref": "#/components/responses/Unavailable"}
        }
      }
    },
    "/healthz": {
      "get": {
        "operationId": "healthz", "summary": "Liveness: the process answers",
        "responses": {"200": {"description": "Alive", "content": {"application/json": {"schema": {"$ref": "#/components/schemas/Status"}}}},
                      "405": {"$ref": "#/components/responses/MethodNotAllowed"}}
      }
    },
    "/readyz": {
      "get": {
        "operationId": "readyz", "summary": "Readiness: 503 while draining; 200 with status busy while the queue is full",
        "responses": {"200": {"description": "Ready", "content": {"application/json": {"schema": {"$ref": "#/components/schemas/Status"}}}},
                      "405": {"$ref": "#/components/responses/MethodNotAllowed"},
                      "503": {"$ref": "#/components/responses/Unavailable"}}
      }
    },
    "/metrics": {
      "get": {
        "operationId": "metrics", "summary": "Prometheus metrics (text format 0.0.4)",
        "responses": {"200": {"description": "Metrics", "content": {"text/plain": {"schema": {"type": "string"}}}},
                      "405": {"$ref": "#/components/responses/MethodNotAllowed"}}
      }
    },
    "/openapi.json": {
      "get": {
        "operationId": "openapi", "summary": "This document",
        "security": [{"bearer": []}, {}],
        "responses": {"200": {"description": "OpenAPI 3.0 document", "content": {"application/json": {"schema": {"type": "object"}}}},
                      "401": {"$ref": "#/components/responses/Unauthorized"},
                      "405": {"$ref": "#/components/responses/MethodNotAllowed"}}
      }
    }
  },
  "components": {
    "securitySchemes": {
      "bearer": {"type": "http", "scheme": "bearer",
                 "description": "Only when the server runs with --token; /healthz, /readyz and /metrics never need it"}
    },
    "schemas": {
      "Point": {"type": "array", "items": {"type": "number"}, "minItems": 2, "maxItems": 2},
      "ReconstructRequest": {
        "type": "object",
        "description": "Either points, or x and y of equal length",
        "properties": {
          "points": {"type": "array", "items": {"$ref": "#/components/schemas/Point"}},
          "x": {"type": "array", "items": {"type": "number"}},
          "y": {"type": "array", "items": {"type": "number"}},
          "options": {
            "type": "object", "additionalProperties": false,
            "properties": {
              "mode": {"type": "string", "enum": ["single", "components", "curves"], "default": "single", "description": "single: one closed curve through all points; components: one closed curve per cluster; curves: open and closed curves, for strokes, scans and edge maps"},
              "delaunay": {"type": "string", "enum": ["auto", "subdiv2d", "cgal"], "default": "auto"},
              "stages": {"type": "boolean", "default": false},
              "denoise": {"type": "boolean", "default": false, "description": "also fit denoised positions along the curves found (Result.fitted); GeoJSON then uses them"},
              "noise": {"oneOf": [{"type": "string", "enum": ["auto", "off"]}, {"type": "number", "exclusiveMinimum": true, "minimum": 0}], "default": "auto", "description": "auto: in single and components mode, stray points far from every curve are left off the curves and listed in Result.outliers; off: every point goes on a curve; a number: as auto, the noise scale in input units, no point within 4 times it of a curve being an outlier"},
              "times": {"type": "boolean", "default": true, "description": "include stats.times_ms; without it equal requests get byte-identical answers"}
            }
          }
        }
      },
      "Curve": {
        "type": "object", "required": ["closed", "indices", "role", "parent"],
        "properties": {
          "closed": {"type": "boolean", "description": "true: a closed curve, the last index connects back to the first, interior on the left; false (curves mode only): an open curve, a stroke"},
          "indices": {"type": "array", "items": {"type": "integer", "minimum": 0}, "minItems": 1, "description": "input indices; a closed curve lists each vertex once (at least 3), an open one from one end to the other (an isolated point is an open curve of 1 point)"},
          "role": {"type": "string", "enum": ["outer", "hole", "open"], "description": "outer: bounds a filled region from outside; hole: cuts one out of the outer curve around it; open: an open curve"},
          "parent": {"type": "integer", "nullable": true, "description": "the index of the closed curve directly around this one (the outer curve a hole is in, the hole an island is in), or null"}
        }
      },
      "Result": {
        "type": "object",
        "properties": {
          "curves": {"type": "array", "items": {"$ref": "#/components/schemas/Curve"}},
          "uncovered": {"type": "array", "items": {"type": "integer"}},
          "outliers": {"type": "array", "items": {"type": "integer"}, "description": "stray points far from every curve, on no curve (options.noise)"},
          "duplicates": {"type": "array", "items": {"type": "array", "items": {"type": "integer"}}},
          "stats": {"type": "object"},
          "stages": {"type": "object", "description": "With options.stages"},
          "fitted": {"type": "array", "items": {"$ref": "#/components/schemas/Point"}, "description": "With options.denoise: one position per input point, fitted along its curve with the connectivity found (a local parabola over 17 points along the curve; corners kept by one-sided windows); points on no curve or on one of fewer than 5 points keep their own. The polygon through them is not checked for simplicity"}
        }
      },
      "ImageResult": {
        "allOf": [
          {"$ref": "#/components/schemas/Result"},
          {"type": "object", "properties": {
            "image": {"type": "object", "properties": {"width": {"type": "integer"}, "height": {"type": "integer"}, "channels": {"type": "integer"}, "bit_depth": {"type": "integer"}, "format": {"type": "string", "enum": ["png", "jpeg", "bmp", "tiff", "webp"]}}},
            "points": {"type": "array", "items": {"$ref": "#/components/schemas/Point"}},
            "spacing": {"type": "number", "description": "the sample spacing used, px"},
            "mode": {"type": "string", "enum": ["single", "components", "curves"], "description": "the mode the points were connected in"},
            "sampling": {"type": "object", "properties": {
              "method": {"type": "string", "enum": ["silhouette", "edges"]},
              "threshold": {"type": "number"},
              "source": {"type": "string", "enum": ["alpha", "gray"]},
              "boundaries": {"type": "integer", "description": "silhouette: boundary chains sampled"},
              "smoothing": {"type": "number", "description": "silhouette: sigma (px) of the Gaussian a noisy picture (grain, pixel noise, a speckled mask) was smoothed with before thresholding; 0 for clean pictures"},
              "specks": {"type": "integer", "description": "silhouette of a noisy picture: objects and holes too small to draw at the spacing, left unsampled; 0 for clean pictures"},
              "canny": {"type": "array", "items": {"type": "number"}, "description": "edges: [low, high]"},
              "times_ms": {"type": "object", "properties": {"decode": {"type": "number"}, "mask": {"type": "number"}, "sample": {"type": "number"}}}
            }}
          }}
        ]
      },
      "FeatureCollection": {"type": "object", "description": "RFC 7946 FeatureCollection. One Polygon Feature per outer boundary, its first ring the boundary and its other rings the holes directly inside it, so that the union of the Polygons is the filled region; rings are closed (first position repeated last), exteriors counter-clockwise and holes clockwise in the coordinates as written (for an image: pixels, y down, so clockwise on the screen). Properties {role: outer, curve, indices, holes: [{curve, indices}], parent}: curve numbers the result's curve, indices follow the ring, parent is the hole an island lies in, or null. An open curve is a LineString from one end to the other, or a Point when it has one point, with properties {role: open, curve, indices, closed: false}. Uncovered points, when there are some, are one more Feature, a MultiPoint with properties {role: uncovered, indices}"},
      "Status": {"type": "object", "properties": {"status": {"type": "string", "enum": ["ok", "ready", "busy"]}, "version": {"type": "string", "description": "/healthz only"}, "engines": {"type": "array", "items": {"type": "string", "enum": ["subdiv2d", "cgal"]}, "description": "/healthz only: the Delaunay engines of this build"}}},
      "Error": {
        "type": "object", "required": ["error"],
        "properties": {
          "error": {
            "type": "object", "required": ["code", "message", "details"],
            "properties": {
              "code": {"type": "string"},
              "message": {"type": "string"},
              "details": {"type": "object", "description": "e.g. field, line, column, index, limits"}
            }
          }
        }
      }
    },
    "responses": {
      "BadRequest": {"description": "Malformed JSON, wrong types (details name the field or index), bad parameters, an image that is not one, truncated or blank (parse_error, invalid_option, invalid_parameter, not_an_image, truncated, empty, missing_field, bad_request)", "content": {"application/json": {"schema": {"$ref": "#/components/schemas/Error"}}}},
      "Unauthorized": {"description": "Missing or wrong bearer token (unauthorized)", "content": {"application/json": {"schema": {"$ref": "#/components/schemas/Error"}}}},
      "NotFound": {"description": "No such path (not_found)", "content": {"application/json": {"schema": {"$ref": "#/components/schemas/Error"}}}},
      "RequestTimeout": {"description": "The request line and headers, or a read of the body, took longer than --read-timeout, or the whole request longer than --request-timeout plus 2 s per MiB of body (request_timeout)", "content": {"application/json": {"schema": {"$ref": "#/components/schemas/Error"}}}},
      "HeadersTooLarge": {"description": "Request head over 64 KiB, or a header line over 8 KiB (headers_too_large)", "content": {"application/json": {"schema": {"$ref": "#/components/schemas/Error"}}}},
      "MethodNotAllowed": {"description": "Method not allowed; the Allow header lists the allowed ones (method_not_allowed)", "content": {"application/json": {"schema": {"$ref": "#/components/schemas/Error"}}}},
      "LengthRequired": {"description": "POST without Content-Length, or with Transfer-Encoding (length_required)", "content": {"application/json": {"schema": {"$ref": "#/components/schemas/Error"}}}},
      "TooLarge": {"description": "Body, point count or image too large (body_too_large, too_many_points, too_large), or an estimated peak memory over --max-memory (over_memory_budget)", "content": {"application/json": {"schema": {"$ref": "#/components/schemas/Error"}}}},
      "UnsupportedMediaType": {"description": "Unsupported Content-Type, any Content-Encoding but identity, or an image format that cannot be decoded here (unsupported_media_type, unsupported_encoding, unsupported_format)", "content": {"application/json": {"schema": {"$ref": "#/components/schemas/Error"}}}},
      "Unprocessable": {"description": "Degenerate geometry (too_few_points, collinear, non_finite with details.index) or an engine failure (engine_unavailable, triangulation_failed), or coordinates so large that the boundary's length overflows a double (out_of_range), or more computing time than --max-request-seconds (over_time_budget)", "content": {"application/json": {"schema": {"$ref": "#/components/schemas/Error"}}}},
      "Unavailable": {"description": "Queue full, memory budget taken by other requests, or draining (queue_full, memory_busy, draining); Retry-After says when to retry", "headers": {"Retry-After": {"schema": {"type": "integer"}}}, "content": {"application/json": {"schema": {"$ref": "#/components/schemas/Error"}}}}
    }
  }
}
)json";

}  // namespace

nlohmann::json openapi_document(const Config& config, const char* version) {
  nlohmann::json doc = nlohmann::json::parse(document);
  doc["info"]["version"] = version;
  doc["servers"] = {{{"url", "http://" + config.host + ":" + std::to_string(config.port)}}};
  // 404, 408 and 431 can answer any request; they are listed once per operation for generated
  // clients.
  for (auto& [path, item] : doc["paths"].items()) {
    for (auto& [method, op] : item.items()) {
      op["responses"]["404"] = {{"$ref", "#/components/responses/NotFound"}};
      op["responses"]["408"] = {{"$ref", "#/components/responses/RequestTimeout"}};
      op["responses"]["431"] = {{"$ref", "#/components/responses/HeadersTooLarge"}};
    }
  }
  return doc;
}

}  // namespace connect2d::server
